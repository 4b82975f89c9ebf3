"""What the window's file-side components receive instead of the window itself.

A component that took the window reached into it (its dataset, status bar, other components),
so no piece could be read, tested or changed on its own. Here: where a component finds the open
folder (:class:`OpenFolder`, the session) and the status-bar Reporter (reporting.py's protocol)
the window hands to each of them.
"""

from __future__ import annotations

from typing import Protocol

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox, QStatusBar, QWidget

from ..dataset import Dataset


def ignore_result(_result: object) -> None:
    """For a slot lambda around a call that returns something: Qt drops what a slot returns,
    and the type checker wants a slot to say it returns nothing."""


class OpenFolder(Protocol):
    """The image folder open in the window (the session holds it)."""

    @property
    def dataset(self) -> Dataset | None: ...


class StatusReporter:
    """The window's reporting.Reporter: its status bar, and error boxes over the window."""

    def __init__(self, parent: QWidget, bar: QStatusBar) -> None:
        self.parent = parent  # what error boxes are centred on
        self.bar = bar
        self.last_error: str | None = None  # the last error shown (tests, scripts)

    def message(self, text: str, timeout: int = 0) -> None:
        self.bar.showMessage(text, timeout)

    def current(self) -> str:
        return self.bar.currentMessage()

    def error(self, title: str, text: str) -> QMessageBox:
        """Errors are dialogs, never crashes; non-blocking so work and tests carry on. The text
        is plain: a file's words such as "root element is <html>" must show as written (read as
        rich text, the tag vanished and the paragraphs ran together)."""
        box = QMessageBox(QMessageBox.Icon.Warning, title, text,
                          QMessageBox.StandardButton.Ok, self.parent)
        box.setTextFormat(Qt.TextFormat.PlainText)
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.open()
        self.last_error = text
        self.bar.showMessage(f"{title}: {text.splitlines()[0]}", 10000)
        return box
