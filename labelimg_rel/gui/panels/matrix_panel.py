"""The relation matrix dock: rows subjects, columns objects, the predicate(s) in each cell.

A complete graph (3DRF-Pos: 4 boxes, 12 relations) is read at a glance and fixed with 1-9, Delete
and arrows, without the mouse. The model follows the document's change signals incrementally (an
edit repaints one cell and keeps the current one); edits go through the EditController, so each
is one undoable command with the canvas's inverse completion.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from PyQt5.QtCore import (
    QAbstractTableModel,
    QEvent,
    QModelIndex,
    QSize,
    Qt,
    pyqtSignal,
)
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
from ...review import Issue
from ...view_state import Pair, Suggestions
from ..document import AnnotationDocument
from ..editing import EditController
from ..table_view import TableView

ISSUE_BG = QColor(255, 196, 110)  # warning orange, light enough for black text
PENDING_BG = QColor(200, 238, 205)  # the canvas's suggestion green, pale
PENDING_FG = QColor(0, 100, 40)
DIAGONAL_BG, DIAGONAL_FG = QColor(222, 222, 222), QColor(150, 150, 150)
CURRENT_PEN = QColor(0, 120, 255)  # the canvas's selection blue
SHORT_LABEL = 10  # header labels longer than this are shortened (the tooltip has the full one)
RESIZE_LIMIT = 30  # above this many boxes, fixed column widths: measuring N*N cells is slow
# From this many boxes the matrix is compact, so ten columns fit the dock column at 1366x768:
# headers "#id", cells the predicate's number (its key, as in the legend), tooltips in full.
COMPACT_FROM = 7
HINT = "Rows → columns. 1-9 set predicate, Del remove, arrows move"


def short_label(label: str) -> str:
    """'robot manipulator' -> 'robot': keeps 4 columns inside a narrow dock."""
    if len(label) > SHORT_LABEL and " " in label:
        label = label.split()[0]
    return label if len(label) <= SHORT_LABEL else label[:SHORT_LABEL - 1] + "…"


class RelationMatrixModel(QAbstractTableModel):
    """N x N view of the document's relations; (row, column) = (subject, object)."""

    def __init__(self, doc: AnnotationDocument, suggestions: Suggestions | None = None) -> None:
        super().__init__()
        self.doc = doc
        # Read, never copied: the edit controller keeps them true for canvas and matrix alike.
        self.suggestions = suggestions if suggestions is not None else Suggestions()
        self.ids: list[int] = []  # box ids, the order of both rows and columns
        self._pos: dict[int, int] = {}
        self._cells: dict[Pair, set[int]] = {}  # (subject, object) -> relation ids
        self._cell_of: dict[int, Pair] = {}  # relation id -> its cell, for removals
        self._issues: dict[int, list[str]] = {}  # relation id -> issue messages
        self.predicates: Callable[[], list[str]] = list  # the numbered set (the legend's)
        self.suggestions.observe(self._suggestions_changed)
        doc.reset.connect(self._new_image)
        doc.box_changed.connect(self._box_changed)
        doc.box_removed.connect(lambda _bid: self.rebuild())
        doc.relation_changed.connect(self._relation_changed)
        doc.relation_removed.connect(self._relation_removed)
        doc.edited.connect(self._repaint)
        self.rebuild()

    # ---- document -> cells ----------------------------------------------------------------
    def _new_image(self) -> None:
        self._issues = {}
        self.rebuild()

    def rebuild(self) -> None:
        """Full rebuild: a new image, or the box set changed (rows and columns move)."""
        self.beginResetModel()
        ann = self.doc.ann
        self.ids = sorted(ann.boxes) if ann else []
        self._pos = {bid: i for i, bid in enumerate(self.ids)}
        self._cells, self._cell_of = {}, {}
        for rel in ann.relations.values() if ann else ():
            self._place(rel.id, (rel.subject_id, rel.object_id))
        self.endResetModel()

    def _place(self, rid: int, pair: Pair) -> None:
        self._cells.setdefault(pair, set()).add(rid)
        self._cell_of[rid] = pair

    def _unplace(self, rid: int) -> Pair | None:
        pair = self._cell_of.pop(rid, None)
        if pair is None:
            return None
        ids = self._cells.get(pair)
        if ids is not None:
            ids.discard(rid)
            if not ids:
                del self._cells[pair]
        return pair

    def _cell_changed(self, pair: Pair | None) -> None:
        if pair is not None and pair[0] in self._pos and pair[1] in self._pos:
            index = self.index(self._pos[pair[0]], self._pos[pair[1]])
            self.dataChanged.emit(index, index)

    def _box_changed(self, box_id: int) -> None:
        if box_id not in self._pos:
            self.rebuild()
            return
        self.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, len(self.ids) - 1)
        self.headerDataChanged.emit(Qt.Orientation.Vertical, 0, len(self.ids) - 1)
        self._repaint()  # labels are in every tooltip of its row and column

    def _relation_changed(self, relation_id: int) -> None:
        rel = self.doc.ann.relations.get(relation_id) if self.doc.ann else None
        old = self._unplace(relation_id)
        self._cell_changed(old)
        if rel is not None:
            pair = (rel.subject_id, rel.object_id)
            self._place(relation_id, pair)
            if pair != old:
                self._cell_changed(pair)

    def _relation_removed(self, relation_id: int) -> None:
        self._issues.pop(relation_id, None)
        self._cell_changed(self._unplace(relation_id))

    def _repaint(self) -> None:
        if self.ids:
            self.dataChanged.emit(self.index(0, 0),
                                  self.index(len(self.ids) - 1, len(self.ids) - 1))

    # ---- overlays -------------------------------------------------------------------------
    def set_issues(self, issues: Iterable[Issue]) -> None:
        """Colour the cells of relations named by review issues (the messages go in tooltips)."""
        found: dict[int, list[str]] = {}
        for issue in issues:
            for rid in issue.relation_ids:
                found.setdefault(rid, []).append(issue.message)
        if found != self._issues:
            self._issues = found
            self._repaint()

    def set_issue_relations(self, relation_ids: Iterable[int]) -> None:
        self.set_issues([Issue("issue", "", list(relation_ids))])

    def issue_relations(self) -> set[int]:
        return set(self._issues)

    def _suggestions_changed(self, added: list[Pair], removed: list[Pair]) -> None:
        if len(added) + len(removed) > 64:
            self._repaint()
            return
        for pair in (*added, *removed):
            self._cell_changed(pair)

    # ---- lookups --------------------------------------------------------------------------
    def pair(self, index: QModelIndex) -> Pair | None:
        n = len(self.ids)
        ok = index.isValid() and index.row() < n and index.column() < n
        return (self.ids[index.row()], self.ids[index.column()]) if ok else None

    def relation_ids(self, index: QModelIndex) -> list[int]:
        pair = self.pair(index)
        return sorted(self._cells.get(pair, ())) if pair else []

    def index_of(self, subject_id: int, object_id: int) -> QModelIndex:
        if subject_id not in self._pos or object_id not in self._pos:
            return QModelIndex()
        return self.index(self._pos[subject_id], self._pos[object_id])

    @property
    def compact(self) -> bool:
        return len(self.ids) >= COMPACT_FROM

    def _short(self, predicate: str) -> str:
        """A predicate as the compact matrix shows it: its number key, else its initials."""
        predicates = self.predicates()
        if predicate in predicates[:9]:
            return str(predicates.index(predicate) + 1)
        return "".join(word[0] for word in predicate.split()) or predicate

    # ---- Qt model interface ---------------------------------------------------------------
    def rowCount(self, parent: QModelIndex = QModelIndex()) -> int:  # noqa: N802, B008
        return 0 if parent.isValid() else len(self.ids)

    def columnCount(self, parent: QModelIndex = QModelIndex()) -> int:  # noqa: N802, B008
        return 0 if parent.isValid() else len(self.ids)

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802
                   role: int = Qt.ItemDataRole.DisplayRole) -> object:
        ann = self.doc.ann
        box = ann.boxes.get(self.ids[section]) if ann and 0 <= section < len(self.ids) else None
        if box is None:
            return None
        if role == Qt.ItemDataRole.DisplayRole and self.compact:
            return f"#{box.id}"
        if role == Qt.ItemDataRole.DisplayRole:  # columns on two lines: 4 fit in a dock
            sep = "\n" if orientation == Qt.Orientation.Horizontal else " "
            return f"{short_label(box.label)}{sep}#{box.id}"
        if role == Qt.ItemDataRole.ToolTipRole:
            side = "object" if orientation == Qt.Orientation.Horizontal else "subject"
            return f"{side}: {box.label} #{box.id}"
        return None

    def flags(self, index: QModelIndex) -> Qt.ItemFlags:
        if not index.isValid():
            return Qt.ItemFlags(Qt.ItemFlag.NoItemFlags)
        # The diagonal is reachable by arrows (one cell per key press), never selected.
        enabled = Qt.ItemFlags(Qt.ItemFlag.ItemIsEnabled)
        return enabled | Qt.ItemFlag.ItemIsSelectable if index.row() != index.column() \
            else enabled

    def data(self, index: QModelIndex, role: int = Qt.ItemDataRole.DisplayRole) -> object:
        pair = self.pair(index)
        ann = self.doc.ann
        if pair is None or ann is None:
            return None
        if pair[0] == pair[1]:
            diagonal: dict[int, object] = {Qt.ItemDataRole.BackgroundRole: DIAGONAL_BG,
                                           Qt.ItemDataRole.ForegroundRole: DIAGONAL_FG,
                                           Qt.ItemDataRole.DisplayRole: "—"}
            return diagonal.get(role)
        rels = [ann.relations[r] for r in sorted(self._cells.get(pair, ()))
                if r in ann.relations]
        pending = None if rels else self.suggestions.predicate(*pair)
        if role == Qt.ItemDataRole.DisplayRole:
            name = self._short if self.compact else str
            if rels:
                return "\n".join(name(r.predicate) for r in rels)
            return f"{name(pending)} ?" if pending else ""
        if role == Qt.ItemDataRole.BackgroundRole:
            if any(r.id in self._issues or r.flag for r in rels):
                return ISSUE_BG
            return PENDING_BG if pending else None
        if role == Qt.ItemDataRole.ForegroundRole and pending:
            return PENDING_FG
        if role == Qt.ItemDataRole.ToolTipRole:
            s, o = (f"{ann.boxes[b].label} #{b}" for b in pair)
            if not rels:
                return f"{s} → {pending} → {o} (suggested)" if pending else \
                    f"{s} → (no relation) → {o}"
            lines = [f"{s} → {r.predicate} → {o}" for r in rels]
            lines += [f"⚠ {r.flag}" for r in rels if r.flag]
            lines += [f"⚠ {m}" for r in rels for m in self._issues.get(r.id, []) if m]
            return "\n".join(lines)
        if role == Qt.ItemDataRole.TextAlignmentRole:
            return int(Qt.AlignmentFlag.AlignCenter)
        return None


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
        self.model.dataChanged.connect(lambda *_: self._fit())
        self.model.headerDataChanged.connect(lambda *_: self._fit())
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
            self.view.resizeColumnsToContents()
            n, room = len(self.model.ids), self.view.viewport().width()
            if self.model.compact and self.view.horizontalHeader().length() > room:
                width = max(self.view.horizontalHeader().minimumSectionSize(), room // n)
                for column in range(n):  # equal columns: every one on screen
                    self.view.setColumnWidth(column, width)
            self.view.resizeRowsToContents()
            self.view.updateGeometry()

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
