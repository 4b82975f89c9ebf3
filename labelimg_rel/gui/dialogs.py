"""Small modal pickers: the box label dialog and the predicate picker are one widget.

Fast paths for all-day use: the remembered choice is preselected (Enter accepts it), digits 1-9
pick the N-th entry at once, typing filters the list, and a new name typed in full is accepted
(unknown labels and predicates are kept, never refused). The dialog opens beside the box it is
about (or the cursor), never over it: the user must see what they are naming. It stays inside
the canvas, so it never covers the docks being read (the Predicates dock beside the canvas), and
it is moved before it is shown as well, so a window manager cannot centre it first.
"""

from __future__ import annotations

from PyQt5.QtCore import QEvent, QObject, QPoint, QRect, Qt
from PyQt5.QtGui import QCursor, QGuiApplication, QKeyEvent, QShowEvent
from PyQt5.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QLabel,
    QLineEdit,
    QListWidget,
    QListWidgetItem,
    QMainWindow,
    QMessageBox,
    QVBoxLayout,
    QWidget,
)

PLACEHOLDER = "type to filter · 1-9 picks · Enter"
MARGIN = 12  # screen pixels between the dialog and what it must not cover


def place_beside(size: tuple[int, int], avoid: QRect, screen: QRect) -> QPoint:
    """Top-left for a dialog of ``size`` next to ``avoid`` (right, left, below, above), kept on
    ``screen``; where no side has room, the side that covers least of ``avoid``."""
    w, h = size
    cy = avoid.center().y() - h // 2
    cx = avoid.center().x() - w // 2
    cands = [QPoint(avoid.right() + MARGIN, cy), QPoint(avoid.left() - MARGIN - w, cy),
             QPoint(cx, avoid.bottom() + MARGIN), QPoint(cx, avoid.top() - MARGIN - h)]

    def clamp(p: QPoint) -> QPoint:
        x = min(max(p.x(), screen.left()), screen.right() - w)
        y = min(max(p.y(), screen.top()), screen.bottom() - h)
        return QPoint(int(x), int(y))

    def covered(p: QPoint) -> int:
        r = QRect(p.x(), p.y(), w, h).intersected(avoid)
        return r.width() * r.height() if r.isValid() else 0

    placed = [clamp(p) for p in cands]
    return min(placed, key=lambda p: (covered(p), placed.index(p)))


class ChoiceDialog(QDialog):
    def __init__(self, parent: QWidget | None, title: str, items: list[str],
                 current: str | None = None, hint: str = "", avoid: QRect | None = None
                 ) -> None:
        super().__init__(parent)
        self.setWindowTitle(title)
        self.items = list(items)
        self.avoid = avoid
        self.edit = QLineEdit(self)
        self.edit.setPlaceholderText(PLACEHOLDER)
        fm = self.edit.fontMetrics()
        self.edit.setMinimumWidth(fm.horizontalAdvance(PLACEHOLDER) + 24)  # the hint fits
        self.list = QListWidget(self)
        for i, text in enumerate(self.items):
            entry = QListWidgetItem(f"{i + 1}  {text}" if i < 9 else f"    {text}")
            entry.setData(Qt.ItemDataRole.UserRole, text)
            self.list.addItem(entry)
        ok, cancel = QDialogButtonBox.StandardButton.Ok, QDialogButtonBox.StandardButton.Cancel
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButtons(ok) | cancel, parent=self)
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

    def showEvent(self, event: QShowEvent | None) -> None:  # noqa: N802
        super().showEvent(event)
        move_beside(self, self.avoid, canvas_area(self.parentWidget()))

    def _filter(self, text: str) -> None:
        needle = text.strip().lower()
        first = None
        for row, entry in enumerate(self._entries()):
            value = entry.data(Qt.ItemDataRole.UserRole).lower()
            hit = not needle or needle in value
            entry.setHidden(not hit)
            if hit and first is None and (not needle or value.startswith(needle)):
                first = row
        if first is None:
            first = next((r for r, e in enumerate(self._entries()) if not e.isHidden()), None)
        if first is not None:
            self.list.setCurrentRow(first)
        else:
            self.list.setCurrentRow(-1)

    def _entries(self) -> list[QListWidgetItem]:
        """The list's rows (a row index below count() always has its item)."""
        rows = (self.list.item(row) for row in range(self.list.count()))
        return [entry for entry in rows if entry is not None]

    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        if obj is self.edit and isinstance(event, QKeyEvent) \
                and event.type() == QEvent.Type.KeyPress:
            key = event.key()
            if not self.edit.text() and Qt.Key.Key_1 <= key <= Qt.Key.Key_9:
                n = key - Qt.Key.Key_1
                if n < len(self.items):
                    self._finish(self.items[n])
                    return True
            if key in (Qt.Key.Key_Up, Qt.Key.Key_Down):
                self.list.keyPressEvent(event)
                return True
        return super().eventFilter(obj, event)

    def keyPressEvent(self, event: QKeyEvent | None) -> None:  # noqa: N802
        if event is not None and event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            self._accept_current()
            return
        super().keyPressEvent(event)

    def _accept_current(self) -> None:
        typed = self.edit.text().strip()
        entry = self.list.currentItem()
        chosen = entry.data(Qt.ItemDataRole.UserRole) \
            if entry is not None and not entry.isHidden() else None
        if typed and (chosen is None or chosen.lower() != typed.lower()) and \
                not (chosen and chosen.lower().startswith(typed.lower())):
            chosen = typed  # a new name, typed in full
        if chosen:
            self._finish(chosen)

    def _finish(self, text: str) -> None:
        self.result_text = text
        self.accept()


def canvas_area(parent: QWidget | None) -> QRect | None:
    """The window's central widget (the canvas) in global pixels: where a picker may go."""
    window = parent.window() if parent is not None else None
    central = window.centralWidget() if isinstance(window, QMainWindow) else None
    if central is None or not central.isVisible():
        return None
    return QRect(central.mapToGlobal(QPoint(0, 0)), central.size())


def move_beside(dialog: QWidget, avoid: QRect | None, within: QRect | None = None) -> None:
    """Move a dialog next to ``avoid`` (screen pixels), else next to the cursor: inside
    ``within`` (the canvas) where it fits there without covering ``avoid``, else anywhere on
    the screen (a box matters more than a dock)."""
    screen = QGuiApplication.screenAt(QCursor.pos()) or QGuiApplication.primaryScreen()
    area = screen.availableGeometry() if screen is not None else QRect(0, 0, 1366, 768)
    size = dialog.frameGeometry().size()
    wh = (size.width(), size.height())
    avoid = avoid or QRect(QCursor.pos() - QPoint(8, 8), QCursor.pos() + QPoint(8, 8))
    if within is not None:
        inside = within.intersected(area)
        if inside.width() >= wh[0] and inside.height() >= wh[1]:
            spot = place_beside(wh, avoid, inside)
            if not QRect(spot, size).intersects(avoid):
                dialog.move(spot)
                return
    dialog.move(place_beside(wh, avoid, area))


class _BesideBox(QMessageBox):
    def __init__(self, parent: QWidget | None, avoid: QRect | None) -> None:
        super().__init__(parent)
        self.avoid = avoid

    def showEvent(self, event: QShowEvent | None) -> None:  # noqa: N802
        super().showEvent(event)
        move_beside(self, self.avoid, canvas_area(self.parentWidget()))


def ask_yes_no(parent: QWidget | None, title: str, question: str,
               avoid: QRect | None = None) -> bool:
    """A Yes/No question (Yes preselected) that leaves the boxes it is about in sight."""
    box = _BesideBox(parent, avoid)
    box.setWindowTitle(title)
    box.setTextFormat(Qt.TextFormat.PlainText)  # labels and paths as written, never markup
    box.setText(question)
    box.setIcon(QMessageBox.Icon.Question)
    yes, no = QMessageBox.StandardButton.Yes, QMessageBox.StandardButton.No
    box.setStandardButtons(QMessageBox.StandardButtons(yes) | no)
    box.setDefaultButton(yes)
    box.adjustSize()
    move_beside(box, avoid, canvas_area(parent))  # before the window manager places it
    answer = box.exec_()
    box.deleteLater()
    return answer == yes


def ask_choice(parent: QWidget | None, title: str, items: list[str], current: str | None = None,
               hint: str = "", avoid: QRect | None = None) -> str | None:
    """The picked or typed text, or None; the dialog stays clear of ``avoid`` (screen)."""
    dlg = ChoiceDialog(parent, title, items, current, hint, avoid)
    dlg.adjustSize()
    move_beside(dlg, avoid, canvas_area(parent))  # before the window manager places it
    accepted = dlg.exec_() == QDialog.DialogCode.Accepted
    dlg.deleteLater()
    return dlg.result_text if accepted else None
