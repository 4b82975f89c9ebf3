"""Small modal pickers: the box label dialog and the predicate picker are one widget.

Fast paths for all-day use: the remembered choice is preselected (Enter accepts it), digits 1-9
pick the N-th entry at once, typing filters the list, and a new name typed in full is accepted
(unknown labels and predicates are kept, never refused).
"""

from __future__ import annotations

from PyQt5.QtCore import QEvent, QObject, Qt
from PyQt5.QtGui import QKeyEvent
from PyQt5.QtWidgets import QDialog, QDialogButtonBox, QLabel, QLineEdit, QListWidget, \
    QListWidgetItem, QVBoxLayout, QWidget


class ChoiceDialog(QDialog):
    def __init__(self, parent: QWidget | None, title: str, items: list[str],
                 current: str | None = None, hint: str = "") -> None:
        super().__init__(parent)
        self.setWindowTitle(title)
        self.items = list(items)
        self.edit = QLineEdit(self)
        self.edit.setPlaceholderText("type to filter, 1-9 to pick, Enter to accept")
        self.list = QListWidget(self)
        for i, text in enumerate(self.items):
            entry = QListWidgetItem(f"{i + 1}  {text}" if i < 9 else f"    {text}")
            entry.setData(Qt.UserRole, text)
            self.list.addItem(entry)
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel, parent=self)
        buttons.accepted.connect(self._accept_current)
        buttons.rejected.connect(self.reject)
        layout = QVBoxLayout(self)
        if hint:
            layout.addWidget(QLabel(hint, self))
        layout.addWidget(self.edit)
        layout.addWidget(self.list)
        layout.addWidget(buttons)
        self.edit.textEdited.connect(self._filter)
        self.edit.installEventFilter(self)
        self.list.itemDoubleClicked.connect(lambda _item: self._accept_current())
        self.result_text: str | None = None
        if current in self.items:
            self.list.setCurrentRow(self.items.index(current))
        elif self.items:
            self.list.setCurrentRow(0)
        self.edit.setFocus()

    def _filter(self, text: str) -> None:
        needle = text.strip().lower()
        first = None
        for row in range(self.list.count()):
            entry = self.list.item(row)
            value = entry.data(Qt.UserRole).lower()
            hit = not needle or needle in value
            entry.setHidden(not hit)
            if hit and first is None and (not needle or value.startswith(needle)):
                first = row
        if first is None:
            first = next((r for r in range(self.list.count()) if not self.list.item(r).isHidden()),
                         None)
        if first is not None:
            self.list.setCurrentRow(first)
        else:
            self.list.setCurrentRow(-1)

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802
        if obj is self.edit and event.type() == QEvent.KeyPress:
            key_event: QKeyEvent = event
            key = key_event.key()
            if not self.edit.text() and Qt.Key_1 <= key <= Qt.Key_9:
                n = key - Qt.Key_1
                if n < len(self.items):
                    self._finish(self.items[n])
                    return True
            if key in (Qt.Key_Up, Qt.Key_Down):
                self.list.keyPressEvent(key_event)
                return True
        return super().eventFilter(obj, event)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802
        if event.key() in (Qt.Key_Return, Qt.Key_Enter):
            self._accept_current()
            return
        super().keyPressEvent(event)

    def _accept_current(self) -> None:
        typed = self.edit.text().strip()
        entry = self.list.currentItem()
        chosen = entry.data(Qt.UserRole) if entry is not None and not entry.isHidden() else None
        if typed and (chosen is None or chosen.lower() != typed.lower()) and \
                not (chosen and chosen.lower().startswith(typed.lower())):
            chosen = typed  # a new name, typed in full
        if chosen:
            self._finish(chosen)

    def _finish(self, text: str) -> None:
        self.result_text = text
        self.accept()


def ask_choice(parent: QWidget | None, title: str, items: list[str], current: str | None = None,
               hint: str = "") -> str | None:
    dlg = ChoiceDialog(parent, title, items, current, hint)
    accepted = dlg.exec_() == QDialog.Accepted
    dlg.deleteLater()
    return dlg.result_text if accepted else None
