"""The objects dock: the image's boxes with ids and checkboxes that show or hide them (the
choice lives in the window's BoxVisibility, which the canvas follows too). A line above the list
counts them and says what the checkboxes do: the dock had no count and no word on its ticks."""

from __future__ import annotations

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import QLabel, QListWidget, QListWidgetItem, QVBoxLayout, QWidget

from ...view_state import BoxVisibility
from ..document import AnnotationDocument


class ObjectsPanel(QWidget):
    # Box ids as Python objects: a pyqtSignal(int) aborts the process on a value >= 2**31.
    box_clicked = pyqtSignal(object)

    def __init__(self, doc: AnnotationDocument, visibility: BoxVisibility | None = None) -> None:
        super().__init__()
        self.doc = doc
        self.visibility = visibility if visibility is not None else BoxVisibility()
        self.list = QListWidget()
        self.summary = QLabel("No image open")
        self.summary.setWordWrap(True)
        self.summary.setToolTip("A click selects the box on the canvas; untick to hide it there "
                                "(for this image, not saved)")
        layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.list)
        self.list.itemChanged.connect(self._item_changed)
        self.list.itemClicked.connect(
            lambda item: self.box_clicked.emit(item.data(Qt.ItemDataRole.UserRole)))
        doc.views_reset.connect(self.refresh)  # after the canvas (document.defer_views)
        doc.box_changed.connect(self.refresh)
        doc.box_removed.connect(self.refresh)
        self.visibility.observe(self._visibility_changed)

    def _visibility_changed(self, box_id: int | None, visible: bool) -> None:
        self.list.blockSignals(True)
        for row in range(self.list.count()):
            item = self.list.item(row)
            assert item is not None  # row < count()
            bid = item.data(Qt.ItemDataRole.UserRole)
            if box_id is None or bid == box_id:
                item.setCheckState(Qt.CheckState.Checked if self.visibility.is_visible(bid)
                                   else Qt.CheckState.Unchecked)
        self.list.blockSignals(False)
        self._summarise()

    def _summarise(self) -> None:
        ann = self.doc.ann
        if ann is None:
            self.summary.setText("No image open")
            return
        n = len(ann.boxes)
        hidden = sum(1 for bid in ann.boxes if not self.visibility.is_visible(bid))
        text = f"{n} box{'es' if n != 1 else ''}"
        text += f", {hidden} hidden" if hidden else (" · untick to hide one" if n else "")
        self.summary.setText(text)

    def refresh(self, *_args: object) -> None:
        if self.doc.ann is None:
            self.list.clear()
            self._summarise()
            return
        self.list.blockSignals(True)
        self.list.clear()
        for box in self.doc.ann.boxes.values():
            item = QListWidgetItem(f"#{box.id}  {box.label}" + ("  (difficult)" if box.difficult
                                                               else ""))
            item.setData(Qt.ItemDataRole.UserRole, box.id)
            item.setFlags(item.flags() | Qt.ItemFlag.ItemIsUserCheckable)
            item.setCheckState(Qt.CheckState.Checked if self.visibility.is_visible(box.id)
                               else Qt.CheckState.Unchecked)
            self.list.addItem(item)
        self.list.blockSignals(False)
        self._summarise()

    def _item_changed(self, item: QListWidgetItem) -> None:
        bid = item.data(Qt.ItemDataRole.UserRole)
        self.visibility.set_visible(bid, item.checkState() == Qt.CheckState.Checked)

    def select(self, box_ids: list[int]) -> None:
        self.list.blockSignals(True)
        for row in range(self.list.count()):
            item = self.list.item(row)
            assert item is not None  # row < count()
            item.setSelected(item.data(Qt.ItemDataRole.UserRole) in box_ids)
        self.list.blockSignals(False)
