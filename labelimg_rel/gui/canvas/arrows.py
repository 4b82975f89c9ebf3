"""Relation arrows: one selectable item per relation for hit-testing, one layer that paints all.

Painting thousands of arrows one Python ``paint`` call at a time is too slow for a smooth canvas,
so RelationItem paints nothing (ItemHasNoContents) and only answers Qt's questions about shape and
selection; ArrowLayer caches every arrow's line and head, grouped by style, and draws each group
with one ``drawLines`` and one ``fillPath``. The caches are rebuilt only when an arrow changes.

Dense graphs (more than LABEL_LIMIT visible arrows): only the labels of selected, suggested or
hovered arrows are written (the rest would be an unreadable pile; the relation table lists them
all, and flagged arrows keep their warning colour), and arrows are drawn without antialiasing
and with open chevron heads, in one drawLines call per style, which is about 8x faster.

Below that, plates go where the scene's plate layout put them (plate_layout.py: no two overlap,
none covers a box label); a plate pushed off its arrow gets a thin leader back to it, one with
no room is hidden until its arrow is hovered or selected. While a box is focused (hovered or
selected) its outgoing and incoming arrows take their own colours and the rest are dimmed.
Every arrow is drawn over a contrasting halo, so the warning colour reads on any background.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from typing import cast

from PyQt5.QtCore import QLineF, QPointF, QRectF, Qt
from PyQt5.QtGui import QColor, QPainter, QPainterPath, QPainterPathStroker, QPen, QPolygonF
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsObject, QStyleOptionGraphicsItem, QWidget

from .items import Z_ARROW, Plate
from .plate_layout import RectIndex

Box = tuple[float, float, float, float]  # x, y, width, height
LABEL_LIMIT = 400
SELECTED, WARNING, PENDING = QColor(0, 120, 255), QColor(255, 140, 0), QColor(0, 150, 60)
NORMAL = QColor(20, 20, 20)
OUTGOING, INCOMING = QColor(0, 90, 230), QColor(200, 0, 170)  # of the focused box
PLATE_FILL = QColor(30, 30, 30, 225)
DIM_ALPHA = 50
LEADER_MIN_PX = 3.0  # a plate further than this from its arrow gets a leader line


_ORIGIN, _NO_LINE, _NO_HEAD, _NO_RECT = QPointF(), QLineF(), QPolygonF(), QRectF()


class RelationItem(QGraphicsObject):
    """A directed arrow subject -> object, border to border, with the predicate written on it.

    ``lane`` offsets the arrow to the right of its direction, so A->B and B->A (and several
    predicates between one pair) run side by side instead of on top of each other.
    """

    def __init__(self, relation_id: int, layer: ArrowLayer | None = None) -> None:
        super().__init__()
        self.relation_id = relation_id
        self.layer = layer
        self.setFlags(QGraphicsItem.GraphicsItemFlags(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable)
                      | QGraphicsItem.GraphicsItemFlag.ItemHasNoContents)
        self.setAcceptHoverEvents(True)
        self.setZValue(Z_ARROW)
        self.tag = Plate(centred=True, direction=True)  # the layer writes it; shape() covers it
        self.lane = 0
        self.pair = (0, 0)  # (subject id, object id) as last drawn
        self.gap = 10.0
        self.head = 14.0
        self.pending = False
        self.flagged = False
        self.in_issue = False  # named by a review issue: drawn in the warning colour
        self.hovered = False
        self.role = ""  # "out" / "in": an arrow of the focused box; "dim": of another box
        self.laid_out = False  # placed by the scene's plate layout (else drawn at its anchor)
        self.placed: QRectF | None = None  # the plate's rect in scene units; None = no room
        # Shared blanks until the first geometry (replaced, never changed in place).
        self.anchor = _ORIGIN  # the plate's home on the arrow
        self._anchor_xy = (0.0, 0.0)  # the same, as floats
        self._xy = (0.0, 0.0, 0.0, 0.0)  # the line's ends, as floats
        self._line = _NO_LINE
        self._head_polygon = _NO_HEAD
        self._chevron: list[QLineF] | None = None  # the head as two lines (dense frames)
        self._shape: QPainterPath | None = None
        self._bounds = _NO_RECT
        self._geometry_from: tuple[Box, Box, int, float, float] | None = None

    def changed(self) -> None:
        if self.layer is not None:
            self.layer.invalidate()

    def set_text(self, text: str, flagged: bool) -> None:
        self.flagged = flagged
        if self.tag.set_text(("⚠ " if flagged else "") + text) and self._geometry_from:
            self.prepareGeometryChange()  # the plate's size is in the bounds
            self._update_bounds()
        self.tag.colour = WARNING if flagged else PLATE_FILL
        self._shape = None
        self.changed()

    def set_in_issue(self, value: bool) -> None:
        if value != self.in_issue:
            self.in_issue = value
            self.changed()

    def colour(self) -> QColor:
        if self.isSelected():
            return SELECTED
        if self.flagged or self.in_issue:
            colour = QColor(WARNING)
        elif self.role in ("out", "in"):
            return OUTGOING if self.role == "out" else INCOMING
        else:
            colour = QColor(PENDING if self.pending else NORMAL)
        if self.role == "dim":
            colour.setAlpha(DIM_ALPHA)
        return colour

    def plate_fill(self) -> QColor:
        """The plate's colour: the arrow's own state colour, so a plate names its arrow."""
        if self.isSelected():
            return SELECTED
        if self.flagged or self.in_issue:
            return WARNING
        if self.role in ("out", "in"):
            return OUTGOING if self.role == "out" else INCOMING
        return self.tag.colour

    def set_placement(self, rect: QRectF | None) -> None:
        """Where the plate layout put the plate (None: no room, shown on hover only)."""
        if self.laid_out and rect == self.placed:
            return
        self.prepareGeometryChange()
        self.laid_out, self.placed = True, rect
        self.tag.pos = rect.center() if rect is not None else self.anchor
        self._update_bounds()

    def clear_placement(self) -> None:
        if self.laid_out:
            self.prepareGeometryChange()
            self.laid_out, self.placed = False, None
            self.tag.pos = self.anchor
            self._update_bounds()

    def plate_shown(self) -> bool:
        """Drawn by the layer: placed, or unplaced but hovered or selected."""
        return not self.laid_out or self.placed is not None or self.hovered or self.isSelected()

    def update_geometry(self, a: QRectF, b: QRectF) -> None:
        """Run subject box ``a`` to object box ``b`` in this arrow's lane; nothing to do when
        neither box nor the lane moved since (a dense edit lays out each touched pair again,
        and most of its arrows stay where they are). Plain float arithmetic: G computes 870
        of these at once, and the QPointF / QLineF form cost 55 us each."""
        ra, rb = _xywh(a), _xywh(b)
        given = (ra, rb, self.lane, self.gap, self.head)
        if given == self._geometry_from:
            return
        self._geometry_from = given
        ax, ay, aw, ah = ra
        bx, by, bw, bh = rb
        # Qt's own steps (QLineF.normalVector().unitVector(), length()), so every arrow lands
        # on the very same doubles as before: plate order breaks ties on these lengths.
        cax, cay, cbx, cby = ax + aw / 2, ay + ah / 2, bx + bw / 2, by + bh / 2
        dx, dy = cbx - cax, cby - cay
        if math.sqrt(dx * dx + dy * dy) < 1e-6:
            dx, dy = (cax + 1) - cax, 0.0
        nx, ny = (cax + dy) - cax, (cay - dx) - cay
        n = math.sqrt(nx * nx + ny * ny)
        g = self.gap * (self.lane + 0.5)
        ox, oy = ((cax + nx / n) - cax) * g, ((cay + ny / n) - cay) * g
        sx, sy, ex, ey = cax + ox, cay + oy, cbx + ox, cby + oy
        p1x, p1y = _exit(ra, sx, sy, ex, ey)
        p2x, p2y = _exit(rb, ex, ey, sx, sy)
        if _length(p2x - p1x, p2y - p1y) < self.head or \
                _length(p2x - sx, p2y - sy) < _length(p1x - sx, p1y - sy):
            p1x, p1y, p2x, p2y = sx, sy, ex, ey  # overlapping boxes: centre to centre
        self.prepareGeometryChange()
        self._xy = (p1x, p1y, p2x, p2y)
        self._line = QLineF(p1x, p1y, p2x, p2y)
        angle = math.atan2(p2y - p1y, p2x - p1x)
        h = self.head
        self._head_polygon = QPolygonF([
            QPointF(p2x, p2y),
            QPointF(p2x - h * math.cos(angle - 0.4), p2y - h * math.sin(angle - 0.4)),
            QPointF(p2x - h * math.cos(angle + 0.4), p2y - h * math.sin(angle + 0.4))])
        self._chevron = None
        # Home nearer the subject, so the labels of A->B and B->A start apart; the plate
        # layout moves it from here and the layer draws it where the layout put it.
        self._anchor_xy = (p1x + (p2x - p1x) * 0.38, p1y + (p2y - p1y) * 0.38)
        self.anchor = QPointF(*self._anchor_xy)
        self.tag.angle = angle
        if not self.laid_out or self.placed is None:
            self.tag.pos = self.anchor
        self._update_bounds()
        self.changed()

    def label_rect(self) -> QRectF:
        """The label's area in scene units at the current zoom (it has a fixed screen size);
        empty while the layout found it no room and it is not shown."""
        box = self._label_box()
        return QRectF(*box) if box is not None else QRectF()

    def _label_box(self) -> Box | None:
        """label_rect as (x, y, w, h) floats, None for empty (bounds read it per arrow)."""
        if self.laid_out:
            if self.placed is not None:
                return _xywh(self.placed)
            if not (self.hovered or self.isSelected()):
                return None
        return self.anchor_box()

    def anchor_rect(self) -> QRectF:
        """The plate's size at its home on the arrow (where a hidden plate shows on hover)."""
        return QRectF(*self.anchor_box())

    def anchor_box(self) -> Box:
        """anchor_rect as (x, y, w, h) floats."""
        s = self.layer.view_scale if self.layer is not None else 1.0
        x, y, w, h = self.tag.box
        ax, ay = self._anchor_xy
        return (ax + x / s, ay + y / s, w / s, h / s)

    def _update_bounds(self) -> None:
        m = max(self.gap, self.head)
        x1, y1, x2, y2 = self._xy
        left, top, right, bottom = min(x1, x2) - m, min(y1, y2) - m, max(x1, x2) + m, \
            max(y1, y2) + m
        box = self._label_box()
        if box is not None and (box[2] or box[3]):  # QRectF.united skips a null rect
            left, top = min(left, box[0]), min(top, box[1])
            right, bottom = max(right, box[0] + box[2]), max(bottom, box[1] + box[3])
        self._bounds = QRectF(left, top, right - left, bottom - top)
        self._shape = None  # built on demand: only hit tests need it

    def zoom_changed(self) -> None:
        self.prepareGeometryChange()
        self._update_bounds()

    def line(self) -> QLineF:
        return self._line

    def head_polygon(self) -> QPolygonF:
        return self._head_polygon

    def chevron(self) -> list[QLineF]:
        """The head as an open chevron (tip to each barb), kept until the arrow moves: a
        dense frame draws these instead of filled heads, and made them anew per rebuild."""
        if self._chevron is None:
            h = self._head_polygon
            self._chevron = [QLineF(h[0], h[1]), QLineF(h[0], h[2])] if h.size() == 3 else []
        return self._chevron

    def boundingRect(self) -> QRectF:  # noqa: N802
        return self._bounds

    def shape(self) -> QPainterPath:
        if self._shape is None:
            path = QPainterPath(self._line.p1())
            path.lineTo(self._line.p2())
            path.addPolygon(self._head_polygon)
            stroker = QPainterPathStroker()
            stroker.setWidth(self.gap * 0.9)  # narrower than a lane: neighbours never overlap
            self._shape = stroker.createStroke(path)
            self._shape.addRect(self.label_rect())  # clicking the label hits the arrow
        return self._shape

    def paint(self, painter: QPainter | None, option: QStyleOptionGraphicsItem | None,
              widget: QWidget | None = None) -> None:
        """Never called (ItemHasNoContents): ArrowLayer paints."""

    def hoverEnterEvent(self, event) -> None:  # noqa: N802, ANN001
        self._set_hovered(True)

    def hoverLeaveEvent(self, event) -> None:  # noqa: N802, ANN001
        self._set_hovered(False)

    def _set_hovered(self, value: bool) -> None:
        self.hovered = value
        if self.laid_out and self.placed is None:
            self.prepareGeometryChange()
            self._update_bounds()
            # Above the other arrows while hovered, so the mouse can move onto the plate this
            # shows without another arrow there taking the hover (and the plate vanishing).
            self.setZValue(Z_ARROW + (0.1 if value else 0.0))
        self.changed()

    def selection_changed(self) -> None:
        """Called by the scene when this arrow was selected or unselected: a hidden plate
        shows (and is hit) while selected. Not an itemChange override: Qt calls that back into
        Python on every flag, z, tooltip, visibility and scene change of every arrow, ten times
        per arrow as it is made (G makes 870)."""
        if self.laid_out and self.placed is None:
            self.prepareGeometryChange()
            self._update_bounds()


class ArrowLayer(QGraphicsItem):
    """Paints every RelationItem of its scene from cached, style-grouped geometry."""

    def __init__(self, items: Callable[[], Iterable[RelationItem]],
                 before_rebuild: Callable[[], object] | None = None) -> None:
        super().__init__()
        self.items = items  # items() -> iterable of arrows
        self.before_rebuild = before_rebuild  # the scene's plate layout, if it is stale
        self.setZValue(Z_ARROW + 0.5)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setAcceptHoverEvents(False)
        # Repainting an unchanged layer (an expose, a hover elsewhere) blits its last drawing:
        # 3,000 arrows took 12 ms to draw. The exposed rect is exact (plates outside it are
        # skipped: zoomed in, most are off screen).
        self.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption)
        self._dirty = True
        self.view_scale = 1.0
        self._bounds = QRectF()
        self._groups: list[_Group] = []
        self._labels: list[RelationItem] = []
        self._written: set[RelationItem] = set()  # the same, for lookups
        self._dense = False

    def invalidate(self) -> None:
        if not self._dirty:
            self._dirty = True
            self.update()

    def set_bounds(self, rect: QRectF) -> None:
        self.prepareGeometryChange()
        self._bounds = rect.adjusted(-50, -50, 50, 50)
        self.invalidate()

    def boundingRect(self) -> QRectF:  # noqa: N802
        return self._bounds

    def plates_written(self) -> list[RelationItem]:
        """The arrows whose plates the next (or last) paint writes."""
        if self._dirty:
            self._rebuild()
        return list(self._labels)

    def writes_plate(self, arrow: RelationItem) -> bool:
        """Whether ``arrow``'s plate is on the canvas to be pointed at: on a dense frame
        only the written ones are (an unwritten plate must not catch a click)."""
        if self._dirty:
            self._rebuild()
        return not self._dense or arrow in self._written

    def dense(self) -> bool:
        return sum(1 for a in self.items() if a.isVisible()) > LABEL_LIMIT

    def _rebuild(self) -> None:
        if self.before_rebuild is not None:
            self.before_rebuild()
        visible = [a for a in self.items() if a.isVisible()]
        self._dense = dense = len(visible) > LABEL_LIMIT
        groups: dict[tuple[int, bool, bool], _Group] = {}
        for arrow in visible:
            colour = arrow.colour()
            key = (colour.rgba(), arrow.isSelected(), arrow.pending)
            group = groups.get(key)
            if group is None:
                group = groups[key] = _Group(colour, key[1], key[2])
            group.lines.append(arrow.line())
            if dense:  # open chevron heads
                group.chevrons.extend(arrow.chevron())
            else:
                group.heads.append(arrow.head_polygon())
        for group in groups.values():
            if not group.pending:  # solid shafts: shafts and heads in one call
                group.lines.extend(group.chevrons)
                group.chevrons = []
        # Dimmed first, selected last, so emphasised arrows are drawn on top.
        self._groups = sorted(groups.values(), key=lambda g: (g.selected, g.colour.alpha()))
        if dense:
            self._labels = _dense_labels(visible)
        else:
            shown = [a for a in visible if a.plate_shown()]
            # Hidden plates shown for hover or selection go on top; dimmed ones underneath.
            self._labels = sorted(shown, key=lambda a: (a.role != "dim", a.placed is None
                                                        and a.laid_out, a.isSelected()))
        self._written = set(self._labels)
        self._dirty = False

    def paint(self, painter: QPainter | None, option: QStyleOptionGraphicsItem | None,
              widget: QWidget | None = None) -> None:
        assert painter is not None
        if self._dirty:
            self._rebuild()
        painter.save()
        if self._dense:
            painter.setRenderHint(QPainter.Antialiasing, False)
        for group in self._groups:
            colour, lines, heads = group.colour, group.lines, group.heads
            width = 4 if group.selected else 2
            if not self._dense and colour.alpha() > DIM_ALPHA:
                painter.setPen(_pen(_halo(colour), width + 3, halo=True))
                painter.setBrush(Qt.BrushStyle.NoBrush)
                painter.drawLines(lines)  # type: ignore[call-overload]  # PyQt5 takes a list
                for head in heads:
                    painter.drawPolygon(head)
            painter.setPen(_pen(colour, width, dashed=group.pending))
            painter.drawLines(lines)  # type: ignore[call-overload]  # PyQt5 takes a list
            if group.chevrons:  # a dashed shaft's head reads better solid (and dashing it
                painter.setPen(_pen(colour, width))  # cost a third of the lines' time)
                painter.drawLines(group.chevrons)  # type: ignore[call-overload]
            if heads:
                painter.setPen(Qt.PenStyle.NoPen)
                painter.setBrush(colour)
                for head in heads:
                    painter.drawConvexPolygon(head)
        painter.restore()
        if not self._labels:
            return
        area = _painted_area(painter, option)
        labels = [a for a in self._labels if area.intersects(a.label_rect())]
        if not labels:
            return
        world = painter.worldTransform()
        painter.save()
        painter.resetTransform()
        if not self._dense:  # a dense frame's plates sit at their arrows: no leaders
            for arrow in labels:  # leaders first: plates cover their inner ends
                at = world.map(arrow.tag.pos)
                foot = world.map(_foot(arrow.line(), arrow.tag.pos))
                if QLineF(at, foot).length() > LEADER_MIN_PX:
                    painter.setPen(_pen(arrow.colour(), 1, cosmetic=False))
                    painter.drawLine(at, foot)
        for arrow in labels:
            tag = arrow.tag
            at = world.map(tag.pos)
            painter.setOpacity(0.3 if arrow.role == "dim" else 1.0)
            tag.outline = _WHITE if arrow.role in ("out", "in") else None
            painter.translate(at)
            tag.paint(painter, arrow.plate_fill())
            painter.translate(-at)
        painter.restore()


def _painted_area(painter: QPainter, option: QStyleOptionGraphicsItem | None) -> QRectF:
    """What this paint can reach, in item (scene) units: the exposed rect, within the clip
    and the device (Qt's device cache passes the whole item as exposed, but its pixmap is only
    the viewport's size)."""
    world = painter.worldTransform()
    inverse, ok = world.inverted()
    device = painter.device()
    area = option.exposedRect if option is not None else None
    if ok and device is not None:
        reach = inverse.mapRect(QRectF(0, 0, device.width(), device.height()))
        area = reach if area is None or area.isEmpty() else area & reach
    if painter.hasClipping():
        clip = painter.clipBoundingRect()
        area = clip if area is None else area & clip
    return area if area is not None else QRectF(-1e12, -1e12, 2e12, 2e12)


class _Group:
    """Arrows of one style, drawn together: shafts, filled heads or open chevrons."""

    __slots__ = ("colour", "selected", "pending", "lines", "heads", "chevrons")

    def __init__(self, colour: QColor, selected: bool, pending: bool) -> None:
        self.colour, self.selected, self.pending = colour, selected, pending
        self.lines: list[QLineF] = []
        self.heads: list[QPolygonF] = []
        self.chevrons: list[QLineF] = []


_WHITE = QColor(Qt.GlobalColor.white)
_PENS: dict[tuple[int, int, bool, bool, bool], QPen] = {}


def _pen(colour: QColor, width: int, dashed: bool = False, halo: bool = False,
         cosmetic: bool = True) -> QPen:
    """A pen made once per style: a frame draws a handful of styles every paint."""
    key = (colour.rgba(), width, dashed, halo, cosmetic)
    pen = _PENS.get(key)
    if pen is None:
        pen = QPen(colour, width)
        pen.setCosmetic(cosmetic)
        if dashed:
            pen.setStyle(Qt.PenStyle.DashLine)
        if halo:
            pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        if len(_PENS) < 1000:
            _PENS[key] = pen
    return pen


def _dense_labels(visible: list[RelationItem]) -> list[RelationItem]:
    """The plates a dense frame writes: every selected or hovered arrow's, and the pending
    suggestions' where they do not cover one already written (in order: 870 plates of a
    30-box G were a pile no one could read, and most of its paint)."""
    shown = [a for a in visible if a.isSelected() or a.hovered]
    pending = [a for a in visible if a.pending and not (a.isSelected() or a.hovered)]
    if not pending:
        return shown
    boxes = [(x, y, x + w, y + h) for x, y, w, h in (a.anchor_box() for a in pending)]
    index = RectIndex(max(max(b[2] - b[0], b[3] - b[1]) for b in boxes) * 2)
    for a in shown:
        r = a.label_rect()
        index.add((r.left(), r.top(), r.right(), r.bottom()))
    for a, box in zip(pending, boxes, strict=True):
        if not index.hits(box):
            index.add(box)
            shown.insert(0, a)  # under the selected and hovered ones
    return shown


def _halo(colour: QColor) -> QColor:
    """A contrasting underlay: light under dark or saturated colours, dark under light ones."""
    halo = QColor(Qt.GlobalColor.black if colour.lightnessF() > 0.7 else Qt.GlobalColor.white)
    halo.setAlpha(min(200, colour.alpha()))
    return halo


def _xywh(r: QRectF) -> Box:
    """(x, y, w, h) of ``r`` in one call (PyQt types getRect's out-values as optional)."""
    return cast(Box, r.getRect())


def _length(dx: float, dy: float) -> float:
    """QLineF.length()'s arithmetic (not math.hypot's, which rounds differently)."""
    return math.sqrt(dx * dx + dy * dy)


def _exit(rect: Box, x: float, y: float, tx: float, ty: float
          ) -> tuple[float, float]:
    """Where the ray from (x, y) towards (tx, ty) leaves
    ``rect`` (x, y, w, h), or (x, y) itself when it starts outside."""
    left, top, w, h = rect
    right, bottom = left + w, top + h
    if not (left <= x <= right and top <= y <= bottom):
        return x, y
    dx, dy = tx - x, ty - y
    ts = []
    if dx:
        ts += [(left - x) / dx, (right - x) / dx]
    if dy:
        ts += [(top - y) / dy, (bottom - y) / dy]
    t = min((t for t in ts if t > 0), default=0.0)
    return x + dx * t, y + dy * t


def _foot(line: QLineF, p: QPointF) -> QPointF:
    """The point of ``line`` nearest ``p``: where a pushed-aside plate's leader meets it."""
    d = line.p2() - line.p1()
    n = d.x() ** 2 + d.y() ** 2
    if n < 1e-12:
        return line.p1()
    t = ((p.x() - line.x1()) * d.x() + (p.y() - line.y1()) * d.y()) / n
    return line.pointAt(min(max(t, 0.0), 1.0))
