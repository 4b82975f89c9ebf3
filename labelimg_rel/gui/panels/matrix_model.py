"""The relation matrix's model: N x N cells over the document's relations, kept incrementally.

One pass per command step (the document's Change): the cells of its relations are repainted, a
box coming or going inserts or removes its own row and column, and nothing else is redone (870
relations accepted at once are one pass, not 870). Suggestions and review issues colour cells.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Iterable

from PyQt5.QtCore import QAbstractTableModel, QModelIndex, Qt, pyqtSignal
from PyQt5.QtGui import QColor

from ...review import Issue
from ...view_state import Pair, Suggestions
from ..document import AnnotationDocument, Change

ISSUE_BG = QColor(255, 196, 110)  # warning orange, light enough for black text
PENDING_BG = QColor(200, 238, 205)  # the canvas's suggestion green, pale
PENDING_FG = QColor(0, 100, 40)
DIAGONAL_BG, DIAGONAL_FG = QColor(222, 222, 222), QColor(150, 150, 150)
SHORT_LABEL = 10  # header labels longer than this are shortened (the tooltip has the full one)
RESIZE_LIMIT = 30  # above this many boxes, fixed column widths: measuring N*N cells is slow
# From this many boxes the matrix is compact, so ten columns fit the dock column at 1366x768:
# headers "#id", cells the predicate's number (its key, as in the legend), tooltips in full.
COMPACT_FROM = 7
_ROLES = frozenset((Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.BackgroundRole,
                    Qt.ItemDataRole.ForegroundRole, Qt.ItemDataRole.ToolTipRole,
                    Qt.ItemDataRole.TextAlignmentRole))  # the roles data() answers
_DIAGONAL: dict[int, object] = {Qt.ItemDataRole.BackgroundRole: DIAGONAL_BG,
                                Qt.ItemDataRole.ForegroundRole: DIAGONAL_FG,
                                Qt.ItemDataRole.DisplayRole: "—"}
_CENTRED = int(Qt.AlignmentFlag.AlignCenter)


def short_label(label: str) -> str:
    """'robot manipulator' -> 'robot': keeps 4 columns inside a narrow dock."""
    if len(label) > SHORT_LABEL and " " in label:
        label = label.split()[0]
    return label if len(label) <= SHORT_LABEL else label[:SHORT_LABEL - 1] + "…"


class RelationMatrixModel(QAbstractTableModel):
    """N x N view of the document's relations; (row, column) = (subject, object)."""

    step_done = pyqtSignal()  # a command step's cells are updated

    def __init__(self, doc: AnnotationDocument, suggestions: Suggestions | None = None) -> None:
        super().__init__()
        self.doc = doc
        # Read, never copied: the edit controller keeps them true for canvas and matrix alike.
        self.suggestions = suggestions if suggestions is not None else Suggestions()
        self.ids: list[int] = []  # box ids, the order of both rows and columns
        self._cols: list[int] = []  # = ids, but for the moment between a column and its row
        self._pos: dict[int, int] = {}
        self._labels: dict[int, str] = {}  # box id -> label shown (a move changes no text)
        self.in_step = False  # inside one command step's updates (the panel fits once, after)
        self._relabelled = False
        self._texts_changed = False  # suggestions came or went inside the step (cell texts)
        self._cells: dict[Pair, set[int]] = {}  # (subject, object) -> relation ids
        self._cell_of: dict[int, Pair] = {}  # relation id -> its cell, for removals
        self._issues: dict[int, list[str]] = {}  # relation id -> issue messages
        self.predicates: Callable[[], list[str]] = list  # the numbered set (the legend's)
        self.suggestions.observe(self._suggestions_changed)
        doc.views_reset.connect(self._new_image)  # after the canvas (document.defer_views)
        doc.changed.connect(self._changed)
        # A step opens with its first per-id signal: the edit controller drops the accepted
        # suggestions in its own ``changed`` handler, before ours, and the panel must fit once
        # for both, after ours (Enter fitted twice, 43-55 ms CPU on 10 boxes).
        for signal in (doc.relation_removed, doc.box_removed, doc.box_changed,
                       doc.relation_changed):
            signal.connect(self._step_opened)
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
        self._cols = list(self.ids)
        self._pos = {bid: i for i, bid in enumerate(self.ids)}
        self._labels = {b.id: b.label for b in ann.boxes.values()} if ann else {}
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
        self._cells_changed([pair])

    def _cells_changed(self, pairs: Iterable[Pair | None]) -> None:
        """Repaint these cells and no other: one dataChanged per run of them in a row."""
        rows: dict[int, set[int]] = {}
        for pair in pairs:
            if pair is not None and pair[0] in self._pos and pair[1] in self._pos:
                rows.setdefault(self._pos[pair[0]], set()).add(self._pos[pair[1]])
        for row, cols in rows.items():
            runs: list[list[int]] = []
            for col in sorted(cols):
                if runs and col == runs[-1][1] + 1:
                    runs[-1][1] = col
                else:
                    runs.append([col, col])
            for first, last in runs:
                self.dataChanged.emit(self.index(row, first), self.index(row, last))

    def _step_opened(self, _id: int) -> None:
        self.in_step = True

    def _changed(self, change: Change) -> None:
        """One command step: its relations' cells, its boxes' rows and columns, nothing else."""
        compact, rows = self.compact, len(self.ids)
        self.in_step = True
        try:
            cells: list[Pair | None] = []
            for rid in change.relations_removed:
                self._issues.pop(rid, None)
                cells.append(self._unplace(rid))
            for bid in change.boxes_removed:
                self._remove_box(bid)
            for bid in change.boxes:
                if bid in self._pos:
                    self._box_edited(bid)
                else:
                    self._insert_box(bid)
            rels = self.doc.ann.relations if self.doc.ann else {}
            for rid in change.relations:
                cells.append(self._unplace(rid))
                rel = rels.get(rid)
                if rel is not None:
                    self._place(rid, (rel.subject_id, rel.object_id))
                    cells.append((rel.subject_id, rel.object_id))
            if compact != self.compact:  # every header and cell changes its text
                self._repaint()
                self._headers_changed(0, len(self.ids) - 1)
            else:
                self._cells_changed(dict.fromkeys(cells))
        finally:
            self.in_step = False
        if cells or rows != len(self.ids) or change.boxes_removed or self._relabelled \
                or self._texts_changed:
            self.step_done.emit()
        self._relabelled = self._texts_changed = False

    def _headers_changed(self, first: int, last: int) -> None:
        if first <= last:
            self.headerDataChanged.emit(Qt.Orientation.Horizontal, first, last)
            self.headerDataChanged.emit(Qt.Orientation.Vertical, first, last)

    def _box_edited(self, box_id: int) -> None:
        """Moved, resized or relabelled: only a new label changes text (its headers, and the
        tooltips of its row and column)."""
        assert self.doc.ann is not None
        label = self.doc.ann.boxes[box_id].label
        if self._labels.get(box_id) == label:
            return
        self._labels[box_id] = label
        self._relabelled = True
        i, last = self._pos[box_id], len(self.ids) - 1
        self._headers_changed(i, i)
        if last >= 0:
            self.dataChanged.emit(self.index(i, 0), self.index(i, last))
            self.dataChanged.emit(self.index(0, i), self.index(last, i))

    def _remove_box(self, box_id: int) -> None:
        """Its column, then its row, go; the other cells keep their contents and indices
        shift (Qt moves the current cell and the selection with them)."""
        i = self._pos.get(box_id)
        if i is None:
            return
        for pair in [p for p in self._cells if box_id in p]:  # relations went first
            for rid in self._cells.pop(pair):
                self._cell_of.pop(rid, None)
        self.beginRemoveColumns(QModelIndex(), i, i)
        del self._cols[i]
        self.endRemoveColumns()
        self.beginRemoveRows(QModelIndex(), i, i)
        del self.ids[i]
        self._pos = {bid: k for k, bid in enumerate(self.ids)}
        self.endRemoveRows()
        self._labels.pop(box_id, None)

    def _insert_box(self, box_id: int) -> None:
        """A box added (or back from an undo): its column and row, in id order."""
        i = bisect.bisect(self.ids, box_id)
        self.beginInsertColumns(QModelIndex(), i, i)
        self._cols.insert(i, box_id)
        self.endInsertColumns()
        self.beginInsertRows(QModelIndex(), i, i)
        self.ids.insert(i, box_id)
        self._pos = {bid: k for k, bid in enumerate(self.ids)}
        self.endInsertRows()
        assert self.doc.ann is not None
        self._labels[box_id] = self.doc.ann.boxes[box_id].label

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
            changed = {r for r in found.keys() | self._issues.keys()
                       if found.get(r) != self._issues.get(r)}
            self._issues = found
            outer, self.in_step = self.in_step, True  # colours only: no cell changes size
            try:
                self._cells_changed(self._cell_of.get(r) for r in changed)
            finally:
                self.in_step = outer

    def set_issue_relations(self, relation_ids: Iterable[int]) -> None:
        self.set_issues([Issue("issue", "", list(relation_ids))])

    def issue_relations(self) -> set[int]:
        return set(self._issues)

    def _suggestions_changed(self, added: list[Pair], removed: list[Pair]) -> None:
        """Their cells' texts: one fit for all of them, at the end of the step they are in
        (accepted ones go inside the step), or now."""
        outer, self.in_step = self.in_step, True
        try:
            if len(added) + len(removed) > 64:
                self._repaint()
            else:
                self._cells_changed(added + removed)
        finally:
            self.in_step = outer
        if outer:
            self._texts_changed = True
        else:
            self.step_done.emit()

    # ---- lookups --------------------------------------------------------------------------
    def pair(self, index: QModelIndex) -> Pair | None:
        ok = index.isValid() and index.row() < len(self.ids) and index.column() < len(self._cols)
        return (self.ids[index.row()], self._cols[index.column()]) if ok else None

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
        return 0 if parent.isValid() else len(self._cols)

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802
                   role: int = Qt.ItemDataRole.DisplayRole) -> object:
        ann = self.doc.ann
        ids = self._cols if orientation == Qt.Orientation.Horizontal else self.ids
        box = ann.boxes.get(ids[section]) if ann and 0 <= section < len(ids) else None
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
        if role not in _ROLES:  # a cell's paint asks about ten roles; half are never set
            return None
        pair = self.pair(index)
        ann = self.doc.ann
        if pair is None or ann is None:
            return None
        if pair[0] == pair[1]:
            return _DIAGONAL.get(role)
        if role == Qt.ItemDataRole.TextAlignmentRole:
            return _CENTRED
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
        return None
