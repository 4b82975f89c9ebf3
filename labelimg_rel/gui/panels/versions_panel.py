"""The Versions dock: every kept version of the open image's file (when, boxes, relations, who
wrote it), newest first; Restore puts the selected one back into the document as one undo step.
"""

from __future__ import annotations

from datetime import datetime

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import QLabel, QListWidget, QListWidgetItem, QPushButton, QVBoxLayout, QWidget

from ...history import Version


def describe(v: Version) -> str:
    """Two short lines that fit the dock: number, local time and writer; the counts."""
    local = v.time.astimezone()
    when = local.strftime("%H:%M:%S" if local.date() == datetime.now().date()
                          else "%Y-%m-%d %H:%M")

    def n(count: int | None) -> str:
        return "?" if count is None else str(count)
    return f"#{v.index}  {when}  {v.writer}\n    {n(v.boxes)} boxes, {n(v.relations)} relations"


class VersionsPanel(QWidget):
    restore_requested = pyqtSignal(str, int)  # the annotation file, the version's number

    def __init__(self) -> None:
        super().__init__()
        self.note = QLabel("No image open")
        self.note.setWordWrap(True)
        self.list = QListWidget()
        self.list.setObjectName("versions_list")
        self.list.setWordWrap(True)
        self.list.setTextElideMode(Qt.TextElideMode.ElideNone)
        self.restore_button = QPushButton("Restore as an undo step")
        self.restore_button.setObjectName("restore_version")
        self.restore_button.setEnabled(False)
        self.restore_button.clicked.connect(self._restore_clicked)
        self.list.itemDoubleClicked.connect(lambda _item: self._restore_clicked())
        self.list.currentRowChanged.connect(
            lambda row: self.restore_button.setEnabled(row >= 0))
        layout = QVBoxLayout(self)
        layout.addWidget(self.note)
        layout.addWidget(self.list, 1)
        layout.addWidget(self.restore_button)

    def show_versions(self, shown: str, found: list[tuple[str, Version]]) -> None:
        """``found``: (annotation file, version) pairs, newest first; ``shown`` names the
        file(s) in the note."""
        self.list.clear()
        for path, version in found:
            item = QListWidgetItem(describe(version))
            item.setData(Qt.ItemDataRole.UserRole, (path, version.index))
            item.setToolTip(f"{version.path}\nSHA-256 {version.sha}…, {version.size} bytes")
            self.list.addItem(item)
        n = len(found)
        self.note.setText(f"{shown}: {n} kept version{'s' if n != 1 else ''}" if n else
                          f"{shown}: no kept versions yet (each save keeps one)")
        self.restore_button.setEnabled(False)

    def clear(self, text: str = "No image open") -> None:
        self.list.clear()
        self.note.setText(text)
        self.restore_button.setEnabled(False)

    def _restore_clicked(self) -> None:
        item = self.list.currentItem()
        if item is not None:
            path, index = item.data(Qt.ItemDataRole.UserRole)
            self.restore_requested.emit(path, index)
