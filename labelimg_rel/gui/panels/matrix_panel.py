"""The relation matrix dock: rows subjects, columns objects, the predicate(s) in each cell.

A complete graph (3DRF-Pos: 4 boxes, 12 relations) is read at a glance and fixed with 1-9, Delete
and arrows, without the mouse. The model (matrix_model.py) follows the document one command step
at a time and repaints only the cells a step changed; edits go through the EditController, so
each is one undoable command with the canvas's inverse completion.
"""

from __future__ import annotations

from PyQt5.QtCore import QEvent, QModelIndex, QRect, QSize, Qt, pyqtSignal
from PyQt5.QtGui import QColor, QKeyEvent, QPainter, QPen, QShowEvent
from PyQt5.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QSizePolicy,
    QStyle,
    QStyledItemDelegate,
    QStyleOptionViewItem,
    QTableView,
    QVBoxLayout,
    QWidget,
)

from ...model import LabelSet
from ..document import AnnotationDocument
from ..editing import EditController
from ..table_view import TableView
from .matrix_model import (  # noqa: F401 - the panel's names, as before the split
    COMPACT_FROM,
    ISSUE_BG,
    PENDING_BG,
    RESIZE_LIMIT,
    RelationMatrixModel,
    short_label,
)

CURRENT_PEN = QColor(0, 120, 255)  # the canvas's selection blue
HINT = "Rows → columns. 1-9 set predicate, Del remove, arrows move"


class _CellDelegate(QStyledItemDelegate):
    """Keeps the issue/suggestion colour visible on the current cell; a frame marks it instead
    of the selection fill."""

    def __init__(self, view: QTableView) -> None:
        super().__init__(view)
        self.view = view

    def paint(self, painter: QPainter | None, option: QStyleOptionViewItem,
              index: QModelIndex) -> None:
        assert painter is not None
        opt = QStyleOptionViewItem(option)
        opt.state = QStyle.State(opt.state) & ~(QStyle.State(QStyle.StateFlag.State_Selected)
                                                | QStyle.StateFlag.State_HasFocus)
        painter.fillRect(option.rect, opt.palette.base())  # the view drew a selection fill
        super().paint(painter, opt, index)
        if index == self.view.currentIndex():
            painter.save()
            painter.setPen(QPen(CURRENT_PEN if self.view.hasFocus() else Qt.GlobalColor.gray, 2))
            painter.drawRect(option.rect.adjusted(1, 1, -1, -1))
            painter.restore()


class _MatrixView(TableView):
    """The table; takes digits and Delete before the window's shortcuts (Delete deletes the
    canvas selection there) would see them, and Enter/Esc, which the window gives the meaning
    they have on the canvas (accept / discard what is pending)."""

    number_pressed = pyqtSignal(int)
    delete_pressed = pyqtSignal()
    enter_pressed = pyqtSignal()
    escape_pressed = pyqtSignal()

    @staticmethod
    def _ours(event: QKeyEvent) -> bool:
        mod = Qt.KeyboardModifier
        if event.modifiers() & (mod.ControlModifier | mod.AltModifier | mod.MetaModifier):
            return False
        return Qt.Key.Key_1 <= event.key() <= Qt.Key.Key_9 or event.key() in (
            Qt.Key.Key_Delete, Qt.Key.Key_Backspace, Qt.Key.Key_Return, Qt.Key.Key_Enter,
            Qt.Key.Key_Escape)

    def sizeHint(self) -> QSize:  # noqa: N802
        """As tall as its rows, so no empty grid sits between the last row and the legend."""
        hint = super().sizeHint()
        model = self.model()
        if model is not None and model.rowCount() <= RESIZE_LIMIT:
            hint.setHeight(self.horizontalHeader().sizeHint().height()
                           + self.verticalHeader().length() + 2 * self.frameWidth()
                           + self.horizontalScrollBar().sizeHint().height())
        return hint

    def event(self, event: QEvent | None) -> bool:
        assert event is not None
        if event.type() == QEvent.Type.ShortcutOverride and isinstance(event, QKeyEvent) \
                and self._ours(event):
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event: QKeyEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self._ours(event):
            if event.key() in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
                self.delete_pressed.emit()
            elif event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
                self.enter_pressed.emit()
            elif event.key() == Qt.Key.Key_Escape:
                self.escape_pressed.emit()
            else:
                self.number_pressed.emit(event.key() - Qt.Key.Key_0)
            event.accept()
            return
        super().keyPressEvent(event)


class RelationMatrixPanel(QWidget):
    """The dock's widget: the matrix, a key hint and the predicate numbers."""

    relations_selected = pyqtSignal(list)  # relation ids of the current cell (maybe empty)
    pair_selected = pyqtSignal(object, object)  # (subject id, object id) of the current cell
    message = pyqtSignal(str)

    def __init__(self, doc: AnnotationDocument, editor: EditController,
                 labels: LabelSet | None = None) -> None:
        super().__init__()
        # only the table takes focus, and only when used
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.doc, self.editor = doc, editor
        self.labels = labels if labels is not None else editor.labels
        self.model = RelationMatrixModel(doc, editor.suggestions)
        self.model.predicates = lambda: self.labels.predicates
        self.view = _MatrixView()
        self.view.setModel(self.model)
        self.view.setItemDelegate(_CellDelegate(self.view))
        self.view.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.view.setSizePolicy(QSizePolicy.Preferred, QSizePolicy.Maximum)
        self.view.setSelectionMode(QAbstractItemView.SingleSelection)
        self.view.setSelectionBehavior(QAbstractItemView.SelectItems)
        self.view.setEditTriggers(QAbstractItemView.NoEditTriggers)
        self.view.setWordWrap(True)
        self.view.setCornerButtonEnabled(False)
        for header in (self.view.horizontalHeader(), self.view.verticalHeader()):
            header.setSectionResizeMode(QHeaderView.Interactive)
            header.setMinimumSectionSize(24)
        self.view.horizontalHeader().setDefaultAlignment(Qt.AlignmentFlag.AlignCenter)
        self.hint, self.legend = QLabel(HINT), QLabel()
        for label in (self.hint, self.legend):
            label.setWordWrap(True)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.hint)
        layout.addWidget(self.view)
        layout.addWidget(self.legend)
        layout.addStretch(1)
        self._quiet = False
        self._restore: tuple[int, int] | None = None
        self.view.selectionModel().currentChanged.connect(self._current_changed)
        self.view.number_pressed.connect(self.set_number)
        self.view.delete_pressed.connect(self.delete_current)
        self.model.modelAboutToBeReset.connect(self._remember_current)
        self.model.modelReset.connect(self._after_reset)
        self.model.rowsRemoved.connect(self._after_box_removed)
        # Fitted once per command step (a step of 870 relations is many dataChanged).
        self.model.dataChanged.connect(self._fit_outside_steps)
        self.model.headerDataChanged.connect(self._fit_outside_steps)
        self.model.step_done.connect(self._fit)
        editor.labels_changed.connect(self.refresh_legend)
        self._after_reset()
        self.refresh_legend()

    # ---- layout ---------------------------------------------------------------------------
    def _fit(self, force: bool = False) -> None:
        """Cells as small as their text (several predicates stack), for a ~300 px dock. A
        panel not on screen is fitted when it shows, not on every image switch: a dock tabbed
        behind another stays "visible" to Qt, moved off screen, so its visible region tells."""
        on_screen = force or not self.visibleRegion().isEmpty()
        if self.isVisible() and on_screen and len(self.model.ids) <= RESIZE_LIMIT:
            # Each resized section would have the table repaint once more, from a zero timer
            # after the edit's own repaint (a second paint of every cell per edit): the
            # headers stay quiet meanwhile and the table is laid out and repainted once.
            view = self.view
            headers = (view.horizontalHeader(), view.verticalHeader())
            quiet = [header.blockSignals(True) for header in headers]
            try:
                self._fit_sections()
            finally:
                for header, was in zip(headers, quiet, strict=True):
                    header.blockSignals(was)
            view.updateGeometries()
            view.viewport().update()
            view.updateGeometry()

    def _fit_sections(self) -> None:
        texts = self._fit_compact_columns() if self.model.compact else None
        if texts is None:
            self.view.resizeColumnsToContents()
        n, room = len(self.model.ids), self.view.viewport().width()
        if self.model.compact and self.view.horizontalHeader().length() > room:
            width = max(self.view.horizontalHeader().minimumSectionSize(), room // n)
            for column in range(n):  # equal columns: every one on screen
                self.view.setColumnWidth(column, width)
        if texts is None:
            self.view.resizeRowsToContents()
        else:
            self._fit_compact_rows(texts)

    # A compact cell's size follows from its text and its column's width alone (one font,
    # centred), so the compact matrix measures one cell per distinct text (and width), not
    # every cell: Qt's resize*ToContents asked a 30-box matrix 14,400 data() questions, 190 ms
    # on every edit with the matrix on screen. Same sizes as Qt's (the grid line included).
    def _fit_compact_columns(self) -> list[list[object]]:
        """resizeColumnsToContents; returns the cells' texts for the rows."""
        model, view = self.model, self.view
        n, grid = len(model.ids), 1 if view.showGrid() else 0
        texts = [[model.data(model.index(r, c)) for c in range(n)] for r in range(n)]
        sizes: dict[object, int] = {}
        for c in range(n):
            width = view.horizontalHeader().sectionSizeHint(c)
            for r in range(n):
                hint = sizes.get(texts[r][c])
                if hint is None:
                    hint = sizes[texts[r][c]] = view.sizeHintForIndex(model.index(r, c)).width()
                width = max(width, hint + grid)
            view.setColumnWidth(c, width)
        return texts

    def _fit_compact_rows(self, texts: list[list[object]]) -> None:
        """resizeRowsToContents: a text wraps at its column's width, as Qt measures it."""
        model, view = self.model, self.view
        n, grid = len(model.ids), 1 if view.showGrid() else 0
        option = view.viewOptions()
        delegate = view.itemDelegate()
        assert delegate is not None
        sizes: dict[tuple[object, int], int] = {}
        for r in range(n):
            height = view.verticalHeader().sectionSizeHint(r)
            for c in range(n):
                key = (texts[r][c], view.columnWidth(c))
                hint = sizes.get(key)
                if hint is None:  # a rect of no height would not wrap (Qt gives it one)
                    option.rect = QRect(0, 0, key[1], max(1, view.rowHeight(r)))
                    hint = sizes[key] = delegate.sizeHint(option, model.index(r, c)).height()
                height = max(height, hint + grid)
            view.setRowHeight(r, height)

    def _fit_outside_steps(self, *_args: object) -> None:
        if not self.model.in_step:
            self._fit()

    def shown_on_screen(self, visible: bool) -> None:
        """The dock's tab came to the front (QDockWidget.visibilityChanged)."""
        if visible:
            self._fit(force=True)

    def showEvent(self, event: QShowEvent | None) -> None:  # noqa: N802
        super().showEvent(event)
        self._fit(force=True)  # fonts and headers are final only once polished

    def refresh_legend(self) -> None:
        """Which number is which predicate (labels can grow while annotating)."""
        self.legend.setText("   ".join(f"{i + 1} {p}"
                                       for i, p in enumerate(self.labels.predicates[:9])))

    # ---- current cell ---------------------------------------------------------------------
    def current_pair(self) -> tuple[int, int] | None:
        return self.model.pair(self.view.currentIndex())

    def _remember_current(self) -> None:
        self._restore = self.current_pair() or self._restore

    def _after_reset(self) -> None:
        """Keep the cell on the same pair across images (review pair by pair with D)."""
        index = self.model.index_of(*self._restore) if self._restore else QModelIndex()
        if not index.isValid() and len(self.model.ids) > 1:
            index = self.model.index(0, 1)
        self._set_current(index, emit=False)
        self._fit()

    def _after_box_removed(self, *_args: object) -> None:
        """The current cell's box went: Qt moved the current cell, maybe onto the diagonal
        (never selected); it steps off it, in the same row."""
        index, n = self.view.currentIndex(), len(self.model.ids)
        if n > 1 and (not index.isValid() or index.row() == index.column()):
            row = index.row() if index.isValid() else 0
            self._set_current(self.model.index(row, row + 1 if row + 1 < n else row - 1),
                              emit=False)

    def _set_current(self, index: QModelIndex, emit: bool) -> None:
        self._quiet = not emit
        self.view.setCurrentIndex(index)
        self._quiet = False
        if index.isValid():
            self.view.scrollTo(index)

    def select_pair(self, subject_id: int, object_id: int) -> None:
        """Follow the canvas or table: make that pair's cell current, without echoing back."""
        index = self.model.index_of(subject_id, object_id)
        if index.isValid() and index != self.view.currentIndex():
            self._set_current(index, emit=False)

    def follow_relations(self, relation_ids: list[int]) -> None:
        """Follow a selection of relations: the first one's cell becomes current."""
        ann = self.doc.ann
        rels = [ann.relations[r] for r in relation_ids if ann and r in ann.relations]
        if rels:
            self.select_pair(rels[0].subject_id, rels[0].object_id)

    def _current_changed(self, current: QModelIndex, _previous: QModelIndex) -> None:
        if not self._quiet:
            self._announce(current)

    def _announce(self, index: QModelIndex) -> None:
        pair = self.model.pair(index)
        if pair is None:
            return
        self.relations_selected.emit(self.model.relation_ids(index))
        if pair[0] != pair[1]:
            self.pair_selected.emit(pair[0], pair[1])

    # ---- edits ----------------------------------------------------------------------------
    def set_number(self, n: int) -> None:
        """Digit n: the n-th predicate for the current cell. Empty cell: create (with inverse
        completion); one relation: change it, and with inverse completion its mirror cell too,
        without a question (the status bar says what changed); several: change the lowest id,
        unless the predicate is already there."""
        index = self.view.currentIndex()
        pair = self.model.pair(index)
        if pair is None or self.doc.ann is None:
            return
        if pair[0] == pair[1]:
            self.message.emit("A box cannot be related to itself")
            return
        if not 1 <= n <= min(9, len(self.labels.predicates)):
            self.message.emit(f"No predicate number {n}")
            return
        predicate = self.labels.predicates[n - 1]
        rels = [self.doc.ann.relations[r] for r in self.model.relation_ids(index)]
        if not rels:
            self.editor.create_relation(pair[0], pair[1], predicate)
        elif all(r.predicate != predicate for r in rels):
            old = rels[0].predicate
            changed = self.editor.set_predicate(rels[0].id, predicate,
                                                inverse=self.editor.inverse_completion)
            if changed:
                self.message.emit(self._changed_text(changed, old))
        self._announce(self.view.currentIndex())  # canvas and table select the new relation

    def _changed_text(self, changed: list[int], old: str) -> str:
        """'#3 left of → above; mirror #7 now below': what one digit did."""
        ann = self.doc.ann
        assert ann is not None  # the digit changed a relation of the open image
        rels = ann.relations
        text = f"#{changed[0]} {old} → {rels[changed[0]].predicate}"
        for rid in changed[1:]:
            if rid in rels:
                text += f"; mirror #{rid} now {rels[rid].predicate}"
        return text

    def delete_current(self) -> None:
        """Delete/Backspace: remove the cell's relation(s); the editor offers the inverse."""
        index = self.view.currentIndex()
        ids = self.model.relation_ids(index)
        if ids:
            self.editor.delete_relations(ids)
            self._announce(self.view.currentIndex())
