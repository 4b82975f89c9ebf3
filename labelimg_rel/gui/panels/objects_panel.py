"""The objects dock: the image's boxes with ids and visibility checkboxes."""

from __future__ import annotations

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import QListWidget, QListWidgetItem, QVBoxLayout, QWidget

from ..document import AnnotationDocument


class ObjectsPanel(QWidget):
    # Box ids as Python objects: a pyqtSignal(int) aborts the process on a value >= 2**31.
    visibility_changed = pyqtSignal(object, bool)
    box_clicked = pyqtSignal(object)

    def __init__(self, doc: AnnotationDocument) -> None:
        super().__init__()
        self.doc = doc
        self.list = QListWidget()
        self.hidden: set[int] = set()
        layout = QVBoxLayout(self)
        layout.addWidget(self.list)
        self.list.itemChanged.connect(self._item_changed)
        self.list.itemClicked.connect(lambda item: self.box_clicked.emit(item.data(Qt.UserRole)))
        doc.reset.connect(self._reset)
        doc.box_changed.connect(self.refresh)
        doc.box_removed.connect(self.refresh)

    def _reset(self) -> None:
        self.hidden.clear()  # visibility is a view choice per image, not saved
        self.refresh()

    def refresh(self, *_args: object) -> None:
        if self.doc.ann is None:
            self.list.clear()
            return
        self.list.blockSignals(True)
        self.list.clear()
        for box in self.doc.ann.boxes.values():
            item = QListWidgetItem(f"#{box.id}  {box.label}" + ("  (difficult)" if box.difficult
                                                               else ""))
            item.setData(Qt.UserRole, box.id)
            item.setFlags(item.flags() | Qt.ItemIsUserCheckable)
            item.setCheckState(Qt.Unchecked if box.id in self.hidden else Qt.Checked)
            self.list.addItem(item)
        self.list.blockSignals(False)

    def _item_changed(self, item: QListWidgetItem) -> None:
        bid = item.data(Qt.UserRole)
        visible = item.checkState() == Qt.Checked
        (self.hidden.discard if visible else self.hidden.add)(bid)
        self.visibility_changed.emit(bid, visible)

    def select(self, box_ids: list[int]) -> None:
        self.list.blockSignals(True)
        for row in range(self.list.count()):
            item = self.list.item(row)
            item.setSelected(item.data(Qt.UserRole) in box_ids)
        self.list.blockSignals(False)
