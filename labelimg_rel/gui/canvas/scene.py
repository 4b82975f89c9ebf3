"""The canvas scene: shows the document's boxes and arrows and turns gestures into commands.

Gestures: in draw mode a left drag makes a box (the window asks for its label); a left click
on a box picks it as subject, the next click on another box as object; a right drag from one box
to another asks for a predicate. The items follow the document (scene_items.py): an edit
touches only the items it changed, and arrows are laid out again only between boxes it touched.

What is written on the canvas (box labels, predicate plates) is placed by canvas_layout.py so
that nothing overlaps; the layout is redone, coalesced, after edits and zoom changes, never per
paint. A focused box (the one selected, else the one under the mouse) has its arrows told
apart by direction and the rest dimmed; focus-only mode hides the rest.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from PyQt5.QtCore import QEvent, QLineF, QPointF, QRectF, Qt, pyqtSignal
from PyQt5.QtGui import QColor, QPen, QPixmap, QPixmapCache, QTransform
from PyQt5.QtWidgets import (
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsPixmapItem,
    QGraphicsRectItem,
    QGraphicsScene,
    QGraphicsSceneHelpEvent,
    QGraphicsSceneMouseEvent,
)

from ...view_state import BoxVisibility, Pair, Suggestions
from ..document import AnnotationDocument
from .arrow_layer import ArrowLayer
from .arrows import RelationItem
from .canvas_layout import LayoutReport, layout_canvas
from .items import BoxItem
from .pending_hits import PendingPointer
from .plate_state import PlateState
from .scene_focus import CanvasFocus
from .scene_items import SceneItems

MIN_BOX_PX = 3
PIXMAP_CACHE_KB = 96 * 1024  # room for the canvas's item caches (see __init__)


def _dashed_pen(colour: QColor) -> QPen:
    """The rubber band of a gesture in progress: 2 screen pixels at every zoom."""
    pen = QPen(colour, 2, Qt.PenStyle.DashLine)
    pen.setCosmetic(True)
    return pen


class AnnotationScene(CanvasFocus, SceneItems, PendingPointer, QGraphicsScene):
    # Ids travel as Python objects: a pyqtSignal(int) aborts the process on a value >= 2**31.
    box_drawn = pyqtSignal(tuple)  # (x1, y1, x2, y2) in image pixels
    relation_requested = pyqtSignal(object, object)  # subject id, object id (right-drag)
    picks_changed = pyqtSignal()
    box_double_clicked = pyqtSignal(object)
    pending_clicked = pyqtSignal(object, object, bool)  # subject, object, change (not accept)
    focus_changed = pyqtSignal(object)  # the focused box id, or None
    layout_changed = pyqtSignal(object)  # a new LayoutReport: what got placed, what is hidden

    def __init__(self, doc: AnnotationDocument, known_labels: list[str],
                 suggestions: Suggestions | None = None,
                 visibility: BoxVisibility | None = None) -> None:
        super().__init__()
        self.doc = doc
        # The canvas draws these; it never changes them (the edit controller and the objects
        # panel do).
        self.suggestions = suggestions if suggestions is not None else Suggestions()
        self.visibility = visibility if visibility is not None else BoxVisibility()
        self.known_labels = known_labels
        self.pixmap_item = QGraphicsPixmapItem()
        self.pixmap_item.setZValue(-1)
        self.pixmap_item.setTransformationMode(Qt.TransformationMode.SmoothTransformation)
        # Drawn once per image and zoom, then blitted: smooth-scaling the full image into the
        # view took 3-4 ms of every repaint (an edit's, a hover's), same pixels either way.
        # Item caches live in QPixmapCache, 10 MB by default: the image's and the arrows' at
        # a full-HD view are 8 MB each, and an evicted cache is drawn anew on every paint.
        self.pixmap_item.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        QPixmapCache.setCacheLimit(max(QPixmapCache.cacheLimit(), PIXMAP_CACHE_KB))
        self.addItem(self.pixmap_item)
        self.arrow_layer = ArrowLayer(self._all_arrows, self.ensure_layout,
                                      lambda: self.layout_report.label_rects.values())
        self.addItem(self.arrow_layer)
        # Selection restyles arrows; visibility changes go through _visibility_changed.
        self.selectionChanged.connect(self._arrow_selection_changed)
        self.selectionChanged.connect(self.arrow_layer.invalidate)
        self.selectionChanged.connect(self._update_focus)
        self.layout_report = LayoutReport()
        self._layout_dirty = False
        self._layout_posted = False
        self._plate_state = PlateState()  # this canvas's layouts, kept across runs
        self.focus_box: int | None = None
        self.focus_only = False
        self._hover_box: int | None = None
        self.boxes: dict[int, BoxItem] = {}
        self.view_scale = 1.0
        # A frame pre-scaled to the zoom is shown (set_pixmap(prescaled=)): the full image
        # for another zoom, and the zoom it was made for.
        self._full_pixmap: QPixmap | None = None
        self._prescale = 0.0
        self.arrows: dict[int, RelationItem] = {}
        self._selected_arrows: set[RelationItem] = set()
        self._retired: dict[int, RelationItem] = {}  # arrows of removed relations, by id
        self._spare_boxes: list[BoxItem] = []  # hidden, for the next image (scene_items)
        self._spare_arrows: list[RelationItem] = []
        self._gap, self._head = 10.0, 14.0  # arrow lane gap and head length, set per image
        # Arrow indices, so moving one box re-lays out only its own arrows (O(its relations)).
        self._by_pair: dict[frozenset[int], set[int]] = {}
        self._by_box: dict[int, set[frozenset[int]]] = {}
        self.picks: list[int] = []
        # The dashed arrows of self.suggestions, by (subject, object): drawn by the arrow
        # layer, never added to the scene (pending_hits.py points at them).
        self.pending_items: dict[Pair, RelationItem] = {}
        self._hovered_pending: RelationItem | None = None
        self._pending_serial = 0
        # Set by the edit controller: (box id, rect, undo text) -> accepted. The scene never
        # builds commands itself; a move or resize is an intent it hands over.
        self.edit_box_rect: Callable[[int, tuple[int, int, int, int], str], bool] | None = None
        self.drawing = False
        self._draw_origin: QPointF | None = None
        self._draw_item: QGraphicsRectItem | None = None
        self._drag_from: int | None = None
        self._drag_line: QGraphicsLineItem | None = None
        doc.reset.connect(self.rebuild)
        # One pass per command step: before the edit controller's (connected later), so an
        # accepted suggestion's dashed arrow becomes the relation's arrow, not a new item.
        doc.changed.connect(self.on_change)
        self.suggestions.observe(self._suggestions_changed)
        self.visibility.observe(self._visibility_changed)

    # ---- image and full rebuild -----------------------------------------------------------
    def set_view_scale(self, scale: float) -> None:
        if self._full_pixmap is not None and scale != self._prescale:
            self.set_pixmap(self._full_pixmap)  # a pre-scaled frame is sharp at its zoom only
        self.view_scale = self.arrow_layer.view_scale = scale
        for item in self.boxes.values():
            item.set_view_scale(scale)
        for arrow in self._all_arrows():
            arrow.zoom_changed()
        self.schedule_layout()

    def _layout_now(self) -> LayoutReport:
        return layout_canvas(self, self._plate_state)

    def event(self, event: QEvent | None) -> bool:
        if event is not None and self._layout_event(event):
            return True
        if event is not None and event.type() == QEvent.Type.Leave:  # the view passes it on
            self.hover_pending(None)
        return super().event(event)

    def helpEvent(self, event: QGraphicsSceneHelpEvent | None) -> None:  # noqa: N802
        if event is not None and not self.pending_help(event):
            super().helpEvent(event)

    def arrow_metrics(self) -> tuple[float, float]:
        """(lane gap, head length) of this image's arrows, in scene units."""
        return self._gap, self._head

    def _all_arrows(self) -> list[RelationItem]:
        return [*self.arrows.values(), *self.pending_items.values()]

    def all_arrows(self) -> list[RelationItem]:
        """Every arrow on the canvas: relations and pending suggestions."""
        return self._all_arrows()

    def set_image_size(self, width: int, height: int) -> None:
        """Size the canvas before the pixels arrive, so boxes and arrows show at once."""
        self._full_pixmap = None
        self.pixmap_item.setPixmap(QPixmap())
        self.pixmap_item.setTransform(QTransform())
        self.setSceneRect(QRectF(0, 0, width, height))
        self.arrow_layer.set_bounds(self.sceneRect())

    def set_pixmap(self, pixmap: QPixmap, full: bool = True,
                   prescaled: tuple[QPixmap, float] | None = None) -> None:
        """The full image sizes the canvas; a preview (a reduced first decode) is stretched
        over the image rect from set_image_size, so nothing moves when the full one arrives.
        ``prescaled``: the full image already scaled to the view's zoom (device pixels per
        image pixel, at a device pixel ratio of 1), drawn at 1:1 instead (a blit); the full
        one comes back when the zoom changes."""
        self._full_pixmap = None
        cache = QGraphicsItem.CacheMode.DeviceCoordinateCache
        if full and prescaled is not None and not pixmap.isNull():
            small, scale = prescaled
            self._full_pixmap, self._prescale = pixmap, scale
            # Drawn 1:1, it is a blit already: an item cache would only copy it once more.
            if self.pixmap_item.cacheMode() == cache:
                self.pixmap_item.setCacheMode(QGraphicsItem.CacheMode.NoCache)
            self.pixmap_item.setPixmap(small)
            self.pixmap_item.setTransform(QTransform.fromScale(1 / scale, 1 / scale))
            self.setSceneRect(QRectF(pixmap.rect()))
            self.arrow_layer.set_bounds(self.sceneRect())
            return
        if self.pixmap_item.cacheMode() != cache:
            self.pixmap_item.setCacheMode(cache)
        self.pixmap_item.setPixmap(pixmap)
        rect = self.sceneRect()
        if full or pixmap.isNull() or rect.isEmpty():
            self.pixmap_item.setTransform(QTransform())
            self.setSceneRect(QRectF(pixmap.rect()))
        else:
            self.pixmap_item.setTransform(QTransform.fromScale(rect.width() / pixmap.width(),
                                                               rect.height() / pixmap.height()))
        self.arrow_layer.set_bounds(self.sceneRect())

    def image_rect(self) -> QRectF:
        ann = self.doc.ann
        return QRectF(0, 0, ann.width, ann.height) if ann else QRectF()

    # ---- picks (subject, object) ----------------------------------------------------------
    def pick(self, box_id: int) -> None:
        if self.picks and self.picks[-1] == box_id:
            return
        self.picks = [*self.picks, box_id][-2:]
        self._show_roles()

    def set_picks(self, box_ids: list[int]) -> None:
        self.picks = list(box_ids)[-2:]
        self._show_roles()

    def clear_picks(self) -> None:
        if self.picks:
            self.picks = []
            self._show_roles()

    def pair(self) -> tuple[int, int] | None:
        return (self.picks[0], self.picks[1]) if len(self.picks) == 2 else None

    def _show_roles(self) -> None:
        ann = self.doc.ann
        for bid, item in self.boxes.items():
            role = ""
            if bid in self.picks:
                role = "S" if self.picks.index(bid) == 0 else "O"
            if role != item.role:
                assert ann is not None  # boxes are shown for a loaded image only
                item.role = role
                item.set_text(ann.boxes[bid].label)
                item.update()
                self.schedule_layout()
        self.picks_changed.emit()

    def _box_edited(self, box_id: int, rect: tuple[int, int, int, int], text: str) -> None:
        """A move or resize ended: the intent goes out; whoever edits (the controller) answers
        False to refuse it, and the box snaps back."""
        handler = self.edit_box_rect
        if handler is None or not handler(box_id, rect, text):
            self._on_box_changed(box_id)

    # ---- mouse ----------------------------------------------------------------------------
    def cancel_gesture(self) -> bool:
        """Esc mid-gesture: drop the box being drawn, the relation being dragged, or put a box
        being moved or resized back; nothing is created or changed. True if one was running."""
        cancelled = False
        if self._draw_item is not None:
            self.removeItem(self._draw_item)
            self._draw_item = self._draw_origin = None
            cancelled = True
        if self._drag_line is not None:
            self.removeItem(self._drag_line)
            self._drag_line = self._drag_from = None
            cancelled = True
        grabber = self.mouseGrabberItem()
        for box in self.boxes.values():
            if box.cancel_edit():
                cancelled = True
                self._relayout_box(box.box_id)
        if grabber is not None:
            grabber.ungrabMouse()
        return cancelled

    def _box_at(self, pos: QPointF) -> BoxItem | None:
        for item in self.items(pos):
            if isinstance(item, BoxItem):
                return item
        return None

    def _top_item(self, pos: QPointF) -> BoxItem | RelationItem | None:
        """The item a left click acts on: an arrow's label first, then a pending arrow (drawn
        over the rest), then whatever is on top (an arrow drawn over a box wins)."""
        pending = self.pending_at(pos) if self.pending_items else None
        hits: list[BoxItem | RelationItem] = []
        for hit in self.items(pos):
            item: QGraphicsItem | None = hit
            while item is not None and not isinstance(item, (BoxItem, RelationItem)):
                item = item.parentItem()
            if item is not None:
                hits.append(item)
        labelled = [i for i in hits if isinstance(i, RelationItem) and i.label_rect().contains(pos)]
        if pending is not None:
            if pending.label_rect().contains(pos) and self.arrow_layer.writes_plate(pending):
                labelled.append(pending)
            else:
                hits.insert(0, pending)
        if labelled:  # overlapping labels: the one whose centre is nearest
            return min(labelled, key=lambda i: QLineF(i.label_rect().center(), pos).length())
        return hits[0] if hits else None

    def _clamp(self, p: QPointF) -> QPointF:
        r = self.image_rect()
        return QPointF(min(max(p.x(), r.left()), r.right()), min(max(p.y(), r.top()), r.bottom()))

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self.doc.ann is None:
            return
        if self.drawing and event.button() == Qt.MouseButton.LeftButton:
            self._draw_origin = self._clamp(event.scenePos())
            self._draw_item = QGraphicsRectItem(QRectF(self._draw_origin, self._draw_origin))
            self._draw_item.setPen(_dashed_pen(QColor(0, 200, 0)))
            self.addItem(self._draw_item)
            event.accept()
            return
        box = self._box_at(event.scenePos())
        if event.button() == Qt.MouseButton.RightButton and box is not None:
            self._drag_from = box.box_id
            c = box.scene_rect_now().center()
            self._drag_line = QGraphicsLineItem(QLineF(c, c))
            self._drag_line.setPen(_dashed_pen(QColor(0, 120, 255)))
            self.addItem(self._drag_line)
            event.accept()
            return
        if event.button() == Qt.MouseButton.LeftButton:
            top = self._top_item(event.scenePos())
            if isinstance(top, RelationItem) and top.pending:
                s, o = top.pair
                shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
                self.pending_clicked.emit(s, o, shift)
                event.accept()
                return
            if isinstance(top, RelationItem):
                ctrl = bool(event.modifiers() & Qt.KeyboardModifier.ControlModifier)
                self._select_arrow(top, ctrl)
                event.accept()
                return
            if isinstance(top, BoxItem):
                self.pick(top.box_id)
            elif top is None:
                self.clear_picks()
        super().mousePressEvent(event)

    def _select_arrow(self, arrow: RelationItem, toggle: bool) -> None:
        """Select the arrow the click chose (its plate first): Qt's own press handler would
        select whatever item is stacked on top there, e.g. a long arrow under the plate."""
        if toggle:
            arrow.setSelected(not arrow.isSelected())
        elif not arrow.isSelected() or len(self.selectedItems()) > 1:
            self.select_only(relation_ids=[arrow.relation_id])

    def mouseMoveEvent(self, event: QGraphicsSceneMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self._draw_item is not None and self._draw_origin is not None:
            self._draw_item.setRect(QRectF(self._draw_origin,
                                           self._clamp(event.scenePos())).normalized())
            return
        if self._drag_line is not None:
            line = self._drag_line.line()
            self._drag_line.setLine(QLineF(line.p1(), event.scenePos()))
            return
        if self.pending_items or self._hovered_pending is not None:
            self.hover_pending(event.scenePos())
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QGraphicsSceneMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        if self._draw_item is not None:
            r = self._draw_item.rect()
            self.removeItem(self._draw_item)
            self._draw_item = self._draw_origin = None
            if r.width() >= MIN_BOX_PX and r.height() >= MIN_BOX_PX:
                self.box_drawn.emit((r.left(), r.top(), r.right(), r.bottom()))
            return
        if self._drag_line is not None:
            self.removeItem(self._drag_line)
            self._drag_line = None
            src, self._drag_from = self._drag_from, None
            target = self._box_at(event.scenePos())
            if src is not None and target is not None and target.box_id != src:
                self.relation_requested.emit(src, target.box_id)
            return
        super().mouseReleaseEvent(event)

    def mouseDoubleClickEvent(self, event: QGraphicsSceneMouseEvent | None) -> None:  # noqa: N802
        assert event is not None
        top = self._top_item(event.scenePos())
        if isinstance(top, RelationItem) and top.pending:
            self.pending_clicked.emit(*top.pair, True)
            return
        box = self._box_at(event.scenePos())
        if box is not None and not self.drawing:
            self.box_double_clicked.emit(box.box_id)
            return
        super().mouseDoubleClickEvent(event)

    # ---- selection helpers ----------------------------------------------------------------
    def selected_box_ids(self) -> list[int]:
        return [i.box_id for i in self.selectedItems() if isinstance(i, BoxItem)]

    def selected_relation_ids(self) -> list[int]:
        return [i.relation_id for i in self.selectedItems()
                if isinstance(i, RelationItem) and not i.pending]

    def select_only(self, box_ids: Iterable[int] = (), relation_ids: Iterable[int] = ()) -> None:
        self.blockSignals(True)
        self.clearSelection()
        for bid in box_ids:
            if bid in self.boxes:
                self.boxes[bid].setSelected(True)
        for rid in relation_ids:
            if rid in self.arrows:
                self.arrows[rid].setSelected(True)
        self.blockSignals(False)
        self.selectionChanged.emit()
