"""The arrow layer: one item that paints every arrow of its scene (arrows.py has the arrows).

Painting thousands of arrows one Python ``paint`` call at a time is too slow for a smooth canvas,
so the RelationItems paint nothing and this layer caches every arrow's line and head, grouped by
style, and draws each group with one ``drawLines`` (and its filled heads). The caches are rebuilt
only when an arrow changes, and the drawing itself is kept in Qt's device cache, so a repaint
that changes no arrow (an expose, another item's repaint) blits it.

Dense graphs (more than LABEL_LIMIT visible arrows): only the plates of selected and hovered
arrows are written, and of the pending suggestions those that cover no other plate and no box
label; arrows are drawn without antialiasing and with open chevron heads.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from PyQt5.QtCore import QLineF, QPointF, QRectF, Qt
from PyQt5.QtGui import QColor, QPainter, QPen, QPolygonF
from PyQt5.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from .arrows import DIM_ALPHA, LABEL_LIMIT, LEADER_MIN_PX, RelationItem
from .items import Z_ARROW, Plate
from .plate_layout import RectIndex


class ArrowLayer(QGraphicsItem):
    """Paints every RelationItem of its scene from cached, style-grouped geometry."""

    def __init__(self, items: Callable[[], Iterable[RelationItem]],
                 before_rebuild: Callable[[], object] | None = None,
                 obstacles: Callable[[], Iterable[QRectF]] = tuple) -> None:
        super().__init__()
        self.items = items  # items() -> iterable of arrows
        self.before_rebuild = before_rebuild  # the scene's plate layout, if it is stale
        self.obstacles = obstacles  # what a dense frame's plates keep clear of (box labels)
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
            self._labels = _dense_labels(visible, self.obstacles())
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
        # Plates that cannot overlap (placed by the layout; a dense frame's thinned-out
        # suggestions) are drawn in phases, all backgrounds, then all marks, then all texts,
        # each with its pen set once; the rest (shown for hover or selection, on top) one by one.
        if self._dense:
            batch = [a for a in labels if a.pending and not (a.hovered or a.isSelected())]
        else:
            batch = [a for a in labels if a.laid_out and a.placed is not None]
        single = set(labels).difference(batch)
        for opacity in (0.3, 1.0):
            alike = [a for a in batch if (a.role == "dim") == (opacity < 1)]
            if alike:
                painter.setOpacity(opacity)
                _paint_plates(painter, [(a.tag, world.map(a.tag.pos), a) for a in alike])
        for arrow in labels:
            if arrow not in single:
                continue
            tag = arrow.tag
            at = world.map(tag.pos)
            painter.setOpacity(0.3 if arrow.role == "dim" else 1.0)
            tag.outline = _WHITE if arrow.role in ("out", "in") else None
            painter.translate(at)
            tag.paint(painter, arrow.plate_fill())
            painter.translate(-at)
        painter.restore()


def _paint_plates(painter: QPainter, plates: list[tuple[Plate, QPointF, RelationItem]]) -> None:
    """Plates that do not overlap, at device points: the pixels of Plate.paint one by one
    (nothing overlaps, so the order of the phases cannot show), with a third of its calls."""
    parts = []
    for tag, at, arrow in plates:
        tag.outline = _WHITE if arrow.role in ("out", "in") else None
        parts.append(tag.parts(at, arrow.plate_fill()))
    by_style: dict[tuple[int, int], tuple[QPen, QColor, list[QRectF]]] = {}
    for pen, fill, rect, _mark_pen, _mark, _ink, _at, _text in parts:
        by_style.setdefault((id(pen), fill.rgba()), (pen, fill, []))[2].append(rect)
    for pen, fill, rects in by_style.values():
        painter.setPen(pen)
        painter.setBrush(fill)
        painter.drawRects(rects)  # type: ignore[call-overload]  # PyQt5 takes a list
    last: QPen | QColor | None = None
    for part in parts:
        mark_pen, mark = part[3], part[4]
        if mark is not None:
            if mark_pen is not last:
                painter.setPen(mark_pen)
                last = mark_pen
            painter.drawPolyline(mark)
    painter.setFont(Plate.font())
    for part in parts:
        ink = part[5]
        if ink is not last:
            painter.setPen(ink)
            last = ink
        painter.drawStaticText(part[6], part[7])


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


def _dense_labels(visible: list[RelationItem], obstacles: Iterable[QRectF] = ()
                  ) -> list[RelationItem]:
    """The plates a dense frame writes: every selected or hovered arrow's, and the pending
    suggestions' where they cover neither one already written nor an obstacle (a box label)
    (in order: 870 plates of a 30-box G were a pile no one could read, and most of its
    paint)."""
    shown = [a for a in visible if a.isSelected() or a.hovered]
    pending = [a for a in visible if a.pending and not (a.isSelected() or a.hovered)]
    if not pending:
        return shown
    boxes = [(x, y, x + w, y + h) for x, y, w, h in (a.anchor_box() for a in pending)]
    index = RectIndex(max(max(b[2] - b[0], b[3] - b[1]) for b in boxes) * 2)
    for r in [*obstacles, *(a.label_rect() for a in shown)]:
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


def _foot(line: QLineF, p: QPointF) -> QPointF:
    """The point of ``line`` nearest ``p``: where a pushed-aside plate's leader meets it."""
    d = line.p2() - line.p1()
    n = d.x() ** 2 + d.y() ** 2
    if n < 1e-12:
        return line.p1()
    t = ((p.x() - line.x1()) * d.x() + (p.y() - line.y1()) * d.y()) / n
    return line.pointAt(min(max(t, 0.0), 1.0))
