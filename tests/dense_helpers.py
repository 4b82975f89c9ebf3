"""Dense frames for the edit tests: a grid of boxes on disk, and a census of what an edit did to
the canvas items and the relation matrix (items made, cells repainted, rows and columns)."""

from __future__ import annotations

from PyQt5.QtCore import QModelIndex

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.arrows import RelationItem
from labelimg_rel.gui.canvas.items import BoxItem
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations
from tests.conftest import make_image

W, H = 1600, 900


def write_grid(folder, n: int, relations=(), all_pairs: bool = False) -> None:
    """``n`` boxes in a grid over ``folder/a.png`` (ids 1..n), with ``relations`` (s, p, o),
    or with ``all_pairs`` a relation for every ordered pair (the layout's predicate)."""
    make_image(folder / "a.png", (W, H))
    ann = ImageAnnotation(filename="a.png", width=W, height=H)
    cols = max(1, round((n * W / H) ** 0.5))
    rows = -(-n // cols)
    cw, ch = W // cols, H // rows
    for k in range(n):
        x, y = (k % cols) * cw + cw // 8, (k // cols) * ch + ch // 6
        ann.add_box("red container", (x, y, x + cw * 5 // 8, y + ch * 3 // 5))
    if all_pairs:
        relations = all_pair_relations(list(ann.boxes.values()))
    for s, p, o in relations:
        ann.add_relation(s, p, o)
    write_voc(ann, str(folder / "a.xml"))


class Census:
    """Counts what happens from ``start()`` on: canvas items built (every construction, by
    class), and the matrix model's resets, repainted cells (as (row id, column id) pairs),
    and rows / columns inserted or removed."""

    def __init__(self, window, monkeypatch) -> None:
        self.window = window
        self.counting = False
        self.made = {"arrows": 0, "boxes": 0}
        self.resets = 0
        self.cells: set[tuple[int, int]] = set()
        self.rows_removed: list[int] = []
        self.rows_inserted: list[int] = []
        self.columns_removed: list[int] = []
        self.columns_inserted: list[int] = []
        for cls, what in ((RelationItem, "arrows"), (BoxItem, "boxes")):
            init = cls.__init__

            def counted(item, *args, _init=init, _what=what, **kwargs) -> None:
                if self.counting:
                    self.made[_what] += 1
                _init(item, *args, **kwargs)

            monkeypatch.setattr(cls, "__init__", counted)
        model = window.matrix_panel.model
        model.modelReset.connect(self._reset)
        model.dataChanged.connect(self._data)
        model.rowsRemoved.connect(lambda _p, a, _b: self.counting and self.rows_removed.append(a))
        model.rowsInserted.connect(lambda _p, a, _b: self.counting and self.rows_inserted.append(a))
        model.columnsRemoved.connect(
            lambda _p, a, _b: self.counting and self.columns_removed.append(a))
        model.columnsInserted.connect(
            lambda _p, a, _b: self.counting and self.columns_inserted.append(a))

    def start(self) -> Census:
        self.counting = True
        self.made = {"arrows": 0, "boxes": 0}
        self.resets = 0
        self.cells = set()
        self.rows_removed, self.rows_inserted = [], []
        self.columns_removed, self.columns_inserted = [], []
        return self

    def _reset(self) -> None:
        if self.counting:
            self.resets += 1

    def _data(self, top: QModelIndex, bottom: QModelIndex, *_roles) -> None:
        if not self.counting:
            return
        model = self.window.matrix_panel.model
        for r in range(top.row(), bottom.row() + 1):
            for c in range(top.column(), bottom.column() + 1):
                pair = model.pair(model.index(r, c))
                if pair is not None and pair[0] != pair[1]:  # the diagonal shows no relation
                    self.cells.add(pair)


def arrow_objects(window) -> dict[int, RelationItem]:
    return dict(window.scene.arrows)


def box_objects(window) -> dict[int, BoxItem]:
    return dict(window.scene.boxes)


def same_cells(window) -> bool:
    """The window's matrix holds what a matrix built afresh from the document holds."""
    from labelimg_rel.gui.panels.matrix_panel import RelationMatrixModel

    ours = window.matrix_panel.model
    fresh = RelationMatrixModel(window.doc, ours.suggestions)
    fresh.predicates = ours.predicates
    if ours.ids != fresh.ids or ours.columnCount() != fresh.columnCount():
        return False
    return all(ours.index(r, c).data() == fresh.index(r, c).data()
               and ours.relation_ids(ours.index(r, c)) == fresh.relation_ids(fresh.index(r, c))
               for r in range(len(ours.ids)) for c in range(len(ours.ids)))


def free_spot(window, box_id: int) -> tuple[float, float]:
    """A point of the box where a click reaches the box itself, not an arrow or a plate over
    it (a user aims at such a spot on a crowded frame)."""
    from PyQt5.QtCore import QPointF

    box = window.doc.ann.boxes[box_id]
    for fy in (0.08, 0.2, 0.35, 0.5, 0.65, 0.8, 0.92):
        for fx in (0.08, 0.2, 0.35, 0.5, 0.65, 0.8, 0.92):
            x, y = box.xmin + box.width * fx, box.ymin + box.height * fy
            top = window.scene._top_item(QPointF(x, y))
            if top is window.scene.boxes[box_id]:
                return x, y
    raise AssertionError(f"no free spot on box #{box_id}")


def point_on(window, arrow) -> tuple[float, float] | None:
    """A point of ``arrow``'s line (off its plate) where a click or the pointer reaches that
    arrow and nothing else, or None: on a crowded frame other plates and collinear arrows
    cover much of a line, and a user aims at a free stretch."""
    line = arrow.line()
    for k in range(10, 91, 4):
        p = line.pointAt(k / 100)
        if not arrow.label_rect().contains(p) and window.scene._top_item(p) is arrow:
            return p.x(), p.y()
    return None
