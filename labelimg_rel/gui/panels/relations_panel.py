"""The predicate panel: predicate buttons, the relation table, reverse/delete and a filter.

The table is a model/view over the document's relations; editing a predicate cell does not write
the model but asks the window for a command, so the edit is undoable like every other.
"""

from __future__ import annotations

from PyQt5.QtCore import QAbstractTableModel, QItemSelectionModel, QModelIndex, Qt, pyqtSignal
from PyQt5.QtGui import QColor
from PyQt5.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QGridLayout,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QStyledItemDelegate,
    QVBoxLayout,
    QWidget,
)

from ...model import ImageAnnotation
from ..document import AnnotationDocument
from ..table_view import TableView

FILTER_ALL, FILTER_SELECTED, FILTER_NONE = "All relations", "Selected box only", "None"
# Outgoing and incoming relations of the focused box, as on the canvas.
OUT_BG, IN_BG = QColor(215, 228, 255), QColor(250, 218, 244)
COLUMNS = ("#", "Subject", "Predicate", "Object")
RESIZE_ROWS = 50
# The roles data() answers: a view asks for a dozen per cell and paint, most answered None.
_ROLES = frozenset((Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.EditRole,
                    Qt.ItemDataRole.ToolTipRole, Qt.ItemDataRole.BackgroundRole,
                    Qt.ItemDataRole.ForegroundRole))


class RelationTableModel(QAbstractTableModel):
    predicate_edited = pyqtSignal(object, str)  # relation id (object: ids may pass 2**31)

    def __init__(self, doc: AnnotationDocument) -> None:
        super().__init__()
        self.doc = doc
        self.ids: list[int] = []
        self.mode = FILTER_ALL
        self.focus_boxes: set[int] = set()

    def refresh(self) -> None:
        self.beginResetModel()
        ann = self.doc.ann
        rels = list(ann.relations.values()) if ann else []
        if self.mode == FILTER_NONE:
            rels = []
        elif self.mode == FILTER_SELECTED:
            rels = [r for r in rels if {r.subject_id, r.object_id} & self.focus_boxes]
        self.ids = [r.id for r in rels]
        self.endResetModel()

    def rowCount(self, parent: QModelIndex = QModelIndex()) -> int:  # noqa: N802, B008
        return 0 if parent.isValid() else len(self.ids)

    def columnCount(self, parent: QModelIndex = QModelIndex()) -> int:  # noqa: N802, B008
        return len(COLUMNS)

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802, ANN201
                   role: int = Qt.ItemDataRole.DisplayRole):
        if role == Qt.ItemDataRole.DisplayRole and orientation == Qt.Orientation.Horizontal:
            return COLUMNS[section]
        return None

    def data(self, index: QModelIndex, role: int = Qt.ItemDataRole.DisplayRole):  # noqa: ANN201
        ann = self.doc.ann
        if role not in _ROLES or ann is None or not index.isValid():
            return None
        rel = ann.relations.get(self.ids[index.row()])
        if rel is None:
            return None
        col = index.column()
        if role in (Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.EditRole):
            if col == 0:
                return ("⚠ " if rel.flag else "") + str(rel.id)
            if col == 2:
                return rel.predicate
            box = ann.boxes[rel.subject_id if col == 1 else rel.object_id]
            return f"{box.label} #{box.id}"
        if role == Qt.ItemDataRole.ToolTipRole and rel.flag:
            return rel.flag
        if role == Qt.ItemDataRole.ToolTipRole and col in (1, 3):  # the name in full
            box = ann.boxes[rel.subject_id if col == 1 else rel.object_id]
            return f"{box.label} #{box.id}"
        if role == Qt.ItemDataRole.BackgroundRole and rel.flag:
            return QColor(255, 225, 170)
        if role == Qt.ItemDataRole.BackgroundRole and len(self.focus_boxes) == 1:
            if rel.subject_id in self.focus_boxes:
                return OUT_BG
            if rel.object_id in self.focus_boxes:
                return IN_BG
        if role == Qt.ItemDataRole.ForegroundRole and len(self.focus_boxes) == 1:
            return QColor(Qt.GlobalColor.black)
        return None

    def flags(self, index: QModelIndex) -> Qt.ItemFlags:
        base = super().flags(index)
        return base | Qt.ItemFlag.ItemIsEditable if index.column() == 2 else base

    def setData(self, index: QModelIndex, value: object,  # noqa: N802
                role: int = Qt.ItemDataRole.EditRole) -> bool:
        if role != Qt.ItemDataRole.EditRole or index.column() != 2 or not str(value).strip():
            return False
        self.predicate_edited.emit(self.ids[index.row()], str(value).strip())
        return True


class PredicateDelegate(QStyledItemDelegate):
    def __init__(self, predicates: list[str], parent: QWidget) -> None:
        super().__init__(parent)
        self.predicates = predicates

    def createEditor(self, parent: QWidget | None, option, index: QModelIndex) -> QWidget:  # noqa: N802, ANN001
        assert parent is not None
        combo = QComboBox(parent)
        combo.setEditable(True)
        combo.addItems(self.predicates)
        return combo

    def setEditorData(self, editor: QWidget | None, index: QModelIndex) -> None:  # noqa: N802
        assert editor is not None
        editor.setCurrentText(index.data(Qt.ItemDataRole.EditRole))

    def setModelData(self, editor: QWidget | None, model, index: QModelIndex) -> None:  # noqa: N802, ANN001
        assert editor is not None
        model.setData(index, editor.currentText(), Qt.ItemDataRole.EditRole)


class RelationsPanel(QWidget):
    predicate_clicked = pyqtSignal(str)
    create_clicked = pyqtSignal()
    reverse_clicked = pyqtSignal()
    delete_clicked = pyqtSignal()
    relations_selected = pyqtSignal(list)

    def __init__(self, doc: AnnotationDocument, predicates: list[str]) -> None:
        super().__init__()
        self.predicates = predicates
        self.pair_label = QLabel("Click a subject box, then an object box.")
        self.pair_label.setWordWrap(True)
        self.button_grid = QGridLayout()
        self.predicate_buttons: list[QPushButton] = []
        self.create_button = QPushButton("Create predicate (R)")
        self.create_button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.create_button.setToolTip("Relate the picked subject and object: asks for the "
                                      "predicate (R)")
        self.create_button.clicked.connect(self.create_clicked)
        self.model = RelationTableModel(doc)
        self.table = TableView()
        self.table.setModel(self.model)
        self.table.setSelectionBehavior(QAbstractItemView.SelectRows)
        self.table.setEditTriggers(QAbstractItemView.DoubleClicked
                                   | QAbstractItemView.EditKeyPressed)
        self.table.setItemDelegateForColumn(2, PredicateDelegate(predicates, self.table))
        # A narrow column keeps a box's id: "orange c…ner #2", not "orange …" (the text wrapped
        # and its id went to a hidden second line; two orange containers looked the same).
        self.table.setWordWrap(False)
        self.table.setTextElideMode(Qt.TextElideMode.ElideMiddle)
        self.table.verticalHeader().hide()
        # Rows as tall as their text: more relations in sight in a 768 px screen's dock.
        self.table.verticalHeader().setDefaultSectionSize(self.table.fontMetrics().height() + 8)
        header = self.table.horizontalHeader()
        for col, mode in enumerate((QHeaderView.ResizeToContents, QHeaderView.Stretch,
                                    QHeaderView.ResizeToContents, QHeaderView.Stretch)):
            header.setSectionResizeMode(col, mode)
        # Column widths from the rows in sight and a few more, not from every row: Qt measures
        # 1,000 rows by default, on each refresh (an edit on a dense frame).
        header.setResizeContentsPrecision(RESIZE_ROWS)
        self.table.selectionModel().selectionChanged.connect(self._emit_selection)
        self.filter = QComboBox()
        self.filter.addItems([FILTER_ALL, FILTER_SELECTED, FILTER_NONE])
        # As wide as its longest choice: at 6 characters "Selected box only" showed as
        # "Selected bo" (the row has the room beside Create predicate at 1366x768).
        self.filter.setSizeAdjustPolicy(QComboBox.AdjustToContents)
        self.filter.currentTextChanged.connect(self._set_filter)
        self.filter.setToolTip("Which relations the table lists; a selected box switches it to "
                               "that box's relations until nothing is selected")
        self._mode_before: str | None = None  # the filter before a box selection switched it
        reverse = QPushButton("Reverse")
        reverse.clicked.connect(self.reverse_clicked)
        delete = QPushButton("Delete")
        delete.clicked.connect(self.delete_clicked)
        reverse.setToolTip("Swap subject and object of the selected relations (Ctrl+R)")
        delete.setToolTip("Delete the selected relations (Del)")
        for b in (reverse, delete):
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.filter.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.count_label = QLabel()
        # Two rows of buttons, not four: the Files tabs below need the height at 1366x768.
        top = QHBoxLayout()
        top.addWidget(self.create_button)
        top.addStretch(1)
        top.addWidget(self.filter)
        row = QHBoxLayout()
        row.addWidget(reverse)
        row.addWidget(delete)
        row.addStretch(1)
        row.addWidget(self.count_label)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.setSpacing(4)
        layout.addWidget(self.pair_label)
        layout.addLayout(self.button_grid)
        layout.addLayout(top)
        layout.addWidget(self.table, 1)
        layout.addLayout(row)
        self._ready = False  # a pair or relation is picked: the predicate buttons act
        self.set_predicates(predicates)
        self.set_pair_text(self.pair_label.text(), False)  # no image yet: nothing to relate

    def set_predicates(self, predicates: list[str]) -> None:
        for b in self.predicate_buttons:
            b.setParent(None)
        self.predicate_buttons = []
        for i, pred in enumerate(predicates):
            b = QPushButton(f"{i + 1}  {pred}" if i < 9 else pred)
            b.setFocusPolicy(Qt.FocusPolicy.NoFocus)  # the canvas keeps the keys (W, D, 1-9...)
            b.setEnabled(self._ready)  # a predicate added mid-pick follows the others
            b.setToolTip(f"Relate the picked subject and object with '{pred}', or change the "
                         "selected relation to it")
            b.clicked.connect(lambda _checked=False, p=pred: self.predicate_clicked.emit(p))
            self.button_grid.addWidget(b, i // 2, i % 2)
            self.predicate_buttons.append(b)

    def show_pair(self, ann: ImageAnnotation | None, picks: list[int],
                  pair: tuple[int, int] | None, selected: list[int]) -> None:
        """The header says what a predicate button or 1-9 would do now, from the document as
        it is (called after every edit, undo and redo too, so it never names an old
        predicate)."""
        if ann is not None and len(selected) == 1 and selected[0] in ann.relations:
            rel = ann.relations[selected[0]]
            s, o = ann.boxes[rel.subject_id], ann.boxes[rel.object_id]
            self.set_pair_text(f"#{rel.id}: {s.label} #{s.id}  {rel.predicate}  {o.label} "
                               f"#{o.id}\nA predicate button or 1-9 changes it.", True)
            return
        if ann is None or not picks or any(b not in ann.boxes for b in picks):  # one going
            self.set_pair_text("Click a subject box, then an object box.", False)
            return
        s = ann.boxes[picks[0]]
        if pair is None:
            self.set_pair_text(f"Subject: {s.label} #{s.id} — now click the object box", False)
            return
        o = ann.boxes[pair[1]]
        self.set_pair_text(f"{s.label} #{s.id}  →  {o.label} #{o.id}\n"
                           "Pick a predicate (button or 1-9).", True)

    def set_pair_text(self, text: str, ready: bool) -> None:
        self.pair_label.setText(text)
        self._ready = ready
        for b in [*self.predicate_buttons, self.create_button]:
            b.setEnabled(ready)

    def _set_filter(self, mode: str) -> None:
        self.model.mode = mode
        self.refresh()

    def set_focus_boxes(self, box_ids: set[int]) -> None:
        self.model.focus_boxes = box_ids
        if self.model.mode == FILTER_SELECTED:
            self.refresh()
        else:
            self.table.viewport().update()

    def follow_selection(self, box_ids: set[int], anything_selected: bool) -> None:
        """A selected box switches the table to its relations; when nothing is selected any
        more, the filter the user had comes back (a filter they chose meanwhile stays)."""
        if box_ids and self.model.mode != FILTER_SELECTED:
            self._mode_before = self.model.mode
            self.filter.setCurrentText(FILTER_SELECTED)
        elif not anything_selected and self._mode_before is not None:
            mode, self._mode_before = self._mode_before, None
            if self.model.mode == FILTER_SELECTED:
                self.filter.setCurrentText(mode)

    def refresh(self) -> None:
        selected = self.selected_ids()
        self.model.refresh()
        self.select_ids(selected, emit=False)
        ann = self.model.doc.ann
        n = len(ann.relations) if ann else 0
        shown = len(self.model.ids)
        self.count_label.setText(f"{n} relation{'s' if n != 1 else ''}"
                                 + (f", {shown} shown" if shown != n else ""))

    def selected_ids(self) -> list[int]:
        rows = sorted({i.row() for i in self.table.selectionModel().selectedRows()})
        return [self.model.ids[r] for r in rows if r < len(self.model.ids)]

    def select_ids(self, ids: list[int], emit: bool = True) -> None:
        sm = self.table.selectionModel()
        select_rows = QItemSelectionModel.SelectionFlags(QItemSelectionModel.SelectionFlag.Select) \
            | QItemSelectionModel.SelectionFlag.Rows
        sm.blockSignals(not emit)
        self.table.clearSelection()
        for rid in ids:
            if rid in self.model.ids:
                row = self.model.ids.index(rid)
                sm.select(self.model.index(row, 0), select_rows)
                self.table.scrollTo(self.model.index(row, 0))
        sm.blockSignals(False)
        self.table.viewport().update()

    def _emit_selection(self) -> None:
        self.relations_selected.emit(self.selected_ids())
