"""Help → Keyboard Shortcuts (F1): every key of the window in one table, read from the menus'
actions when it opens, so it lists what the keys do now (features add their own actions, such as
Ctrl+H), and never goes stale as a hand-kept list would. The canvas gestures that are no menu
action (digits, Enter, Esc, arrows, mouse) follow, as in README's key table.
"""

from __future__ import annotations

from collections.abc import Iterable

from PyQt5.QtCore import QObject, Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import (
    QAbstractItemView,
    QAction,
    QDialog,
    QDialogButtonBox,
    QHeaderView,
    QMenu,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

GESTURES = [
    ("1-9", "Canvas: relate the picked pair with the N-th predicate; dialogs: the N-th choice"),
    ("Enter", "Accept what is pending: predictions on screen, carried boxes, suggestions"),
    ("Esc", "Cancel drawing; clear picks and suggestions"),
    ("Arrows / Shift+Arrows", "Nudge the selected box 1 / 10 px"),
    ("Double-click a box", "Change its label"),
    ("Right-drag box to box", "Create a relation, subject to object"),
    ("Ctrl+Wheel", "Zoom"),
    ("Middle drag", "Pan"),
]


def plain(text: str) -> str:
    """A menu text as read: no mnemonic ampersand, no trailing ellipsis."""
    return text.replace("&&", "\0").replace("&", "").replace("\0", "&").rstrip("…").strip()


def menu_keys(menus: Iterable[QMenu]) -> list[tuple[str, str, str]]:
    """(keys, action, menu) for each action of ``menus`` (and their submenus) with a key."""
    rows: list[tuple[str, str, str]] = []

    def walk(menu: QMenu, title: str) -> None:
        for act in menu.actions():
            sub = act.menu()
            if isinstance(sub, QMenu):
                walk(sub, title)
            elif act.shortcuts() and not act.isSeparator():
                keys = " / ".join(k.toString(QKeySequence.SequenceFormat.NativeText)
                                  for k in act.shortcuts())
                rows.append((keys, plain(act.text()), title))

    for menu in menus:
        walk(menu, plain(menu.title()))
    return rows


class ShortcutsDialog(QDialog):
    """Not modal: the user reads it beside the canvas and goes on working."""

    def __init__(self, parent: QWidget | None, menus: Iterable[QMenu]) -> None:
        super().__init__(parent)
        self.setWindowTitle("Keyboard Shortcuts")
        rows = [(keys, f"{text} ({menu} menu)") for keys, text, menu in menu_keys(menus)]
        rows += GESTURES
        self.table = QTableWidget(len(rows), 2, self)
        self.table.setObjectName("shortcuts_table")
        self.table.setHorizontalHeaderLabels(["Key", "Does"])
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        rows_header, header = self.table.verticalHeader(), self.table.horizontalHeader()
        assert rows_header is not None and header is not None
        rows_header.hide()
        for row, (keys, text) in enumerate(rows):
            self.table.setItem(row, 0, QTableWidgetItem(keys))
            self.table.setItem(row, 1, QTableWidgetItem(text))
        header.setSectionResizeMode(0, QHeaderView.ResizeMode.ResizeToContents)
        header.setSectionResizeMode(1, QHeaderView.ResizeMode.Stretch)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close, parent=self)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        layout.addWidget(self.table)
        layout.addWidget(buttons)
        self.resize(620, 560)

    def rows(self) -> list[tuple[str, str]]:
        """The table as shown (tests, scripts)."""

        def cell(row: int, col: int) -> str:
            item = self.table.item(row, col)
            return item.text() if item is not None else ""

        return [(cell(row, 0), cell(row, 1)) for row in range(self.table.rowCount())]


class ShortcutsHelp(QObject):
    """Help → Keyboard Shortcuts (F1): ``action`` opens one dialog (raised if already open),
    listing the keys of ``menus`` as they are when it opens."""

    def __init__(self, window: QWidget, menus: Iterable[QMenu]) -> None:
        super().__init__(window)
        self.host, self.menus = window, list(menus)
        self.dialog: ShortcutsDialog | None = None
        self.action = QAction("&Keyboard Shortcuts…", window)
        self.action.setShortcut(QKeySequence("F1"))
        self.action.setToolTip("Every key of the window, read from its menus")
        self.action.triggered.connect(lambda _checked=False: self.show())
        window.addAction(self.action)

    def show(self) -> None:
        if self.dialog is not None and self.dialog.isVisible():
            self.dialog.raise_()
            self.dialog.activateWindow()
            return
        self.dialog = ShortcutsDialog(self.host, self.menus)
        self.dialog.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        self.dialog.destroyed.connect(lambda _obj=None: self._forget())
        self.dialog.show()

    def _forget(self) -> None:
        self.dialog = None
