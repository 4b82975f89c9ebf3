"""Relation arrows: one selectable item per relation for hit-testing, one layer that paints all.

Painting thousands of arrows one Python ``paint`` call at a time is too slow for a smooth canvas,
so RelationItem paints nothing (ItemHasNoContents) and only answers Qt's questions about shape and
selection; ArrowLayer caches every arrow's line and head, grouped by style, and draws each group
with one ``drawLines`` and one ``fillPath``. The caches are rebuilt only when an arrow changes.

Dense graphs (more than LABEL_LIMIT visible arrows): only the labels of selected, suggested or
hovered arrows are written (the rest would be an unreadable pile; the relation table lists them
all, and flagged arrows keep their warning colour), and arrows are drawn without antialiasing
and with open chevron heads, in one drawLines call per style, which is about 8x faster.
"""

from __future__ import annotations

import math

from PyQt5.QtCore import QLineF, QPointF, QRectF, Qt
from PyQt5.QtGui import QColor, QPainter, QPainterPath, QPainterPathStroker, QPen, QPolygonF
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsObject, QStyleOptionGraphicsItem, QWidget

from .items import Z_ARROW, Plate, border_point

LABEL_LIMIT = 400
SELECTED, WARNING, PENDING = QColor(0, 120, 255), QColor(220, 120, 0), QColor(0, 150, 60)
NORMAL = QColor(20, 20, 20)


class RelationItem(QGraphicsObject):
    """A directed arrow subject -> object, border to border, with the predicate written on it.

    ``lane`` offsets the arrow to the right of its direction, so A->B and B->A (and several
    predicates between one pair) run side by side instead of on top of each other.
    """

    def __init__(self, relation_id: int, layer: ArrowLayer | None = None) -> None:
        super().__init__()
        self.relation_id = relation_id
        self.layer = layer
        self.setFlags(QGraphicsItem.ItemIsSelectable | QGraphicsItem.ItemHasNoContents)
        self.setAcceptHoverEvents(True)
        self.setZValue(Z_ARROW)
        self.tag = Plate(centred=True)  # not an item: the layer writes it, shape() covers it
        self.lane = 0
        self.pair = (0, 0)  # (subject id, object id) as last drawn
        self.gap = 10.0
        self.head = 14.0
        self.pending = False
        self.flagged = False
        self.in_issue = False  # named by a review issue: drawn in the warning colour
        self.hovered = False
        self._line = QLineF()
        self._head_polygon = QPolygonF()
        self._shape: QPainterPath | None = None
        self._bounds = QRectF()

    def changed(self) -> None:
        if self.layer is not None:
            self.layer.invalidate()

    def set_text(self, text: str, flagged: bool) -> None:
        self.flagged = flagged
        self.tag.set_text(("⚠ " if flagged else "") + text)
        self.tag.colour = QColor(200, 120, 0) if flagged else QColor(30, 30, 30, 220)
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
            return WARNING
        return PENDING if self.pending else NORMAL

    def update_geometry(self, a: QRectF, b: QRectF) -> None:
        ca, cb = a.center(), b.center()
        line = QLineF(ca, cb)
        if line.length() < 1e-6:
            line = QLineF(ca, ca + QPointF(1, 0))
        n = line.normalVector().unitVector()
        off = QPointF(n.dx(), n.dy()) * (self.gap * (self.lane + 0.5))
        start, end = ca + off, cb + off
        p1 = border_point(a, start, end) if a.contains(start) else start
        p2 = border_point(b, end, start) if b.contains(end) else end
        if QLineF(p1, p2).length() < self.head or \
                QLineF(start, p2).length() < QLineF(start, p1).length():
            p1, p2 = start, end  # overlapping boxes: centre to centre
        self.prepareGeometryChange()
        self._line = QLineF(p1, p2)
        angle = math.atan2(p2.y() - p1.y(), p2.x() - p1.x())
        h = self.head
        self._head_polygon = QPolygonF([
            p2, QPointF(p2.x() - h * math.cos(angle - 0.4), p2.y() - h * math.sin(angle - 0.4)),
            QPointF(p2.x() - h * math.cos(angle + 0.4), p2.y() - h * math.sin(angle + 0.4))])
        # Put the text nearer the subject so the labels of A->B and B->A do not overlap.
        self.tag.pos = self._line.pointAt(0.38)
        self._update_bounds()
        self.changed()

    def label_rect(self) -> QRectF:
        """The label's area in scene units at the current zoom (it has a fixed screen size)."""
        s = self.layer.view_scale if self.layer is not None else 1.0
        r = self.tag.rect
        return QRectF(self.tag.pos.x() + r.x() / s, self.tag.pos.y() + r.y() / s,
                      r.width() / s, r.height() / s)

    def _update_bounds(self) -> None:
        m = max(self.gap, self.head)
        self._bounds = QRectF(self._line.p1(), self._line.p2()).normalized() \
            .adjusted(-m, -m, m, m).united(self.label_rect())
        self._shape = None  # built on demand: only hit tests need it

    def zoom_changed(self) -> None:
        self.prepareGeometryChange()
        self._update_bounds()

    def line(self) -> QLineF:
        return self._line

    def head_polygon(self) -> QPolygonF:
        return self._head_polygon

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

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        """Never called (ItemHasNoContents): ArrowLayer paints."""

    def hoverEnterEvent(self, event) -> None:  # noqa: N802, ANN001
        self.hovered = True
        self.changed()

    def hoverLeaveEvent(self, event) -> None:  # noqa: N802, ANN001
        self.hovered = False
        self.changed()


class ArrowLayer(QGraphicsItem):
    """Paints every RelationItem of its scene from cached, style-grouped geometry."""

    def __init__(self, items: callable) -> None:  # noqa: D107 - items() -> iterable of arrows
        super().__init__()
        self.items = items
        self.setZValue(Z_ARROW + 0.5)
        self.setAcceptedMouseButtons(Qt.NoButton)
        self.setAcceptHoverEvents(False)
        self._dirty = True
        self.view_scale = 1.0
        self._bounds = QRectF()
        self._groups: list[tuple[QColor, bool, bool, list[QLineF], list[QPolygonF]]] = []
        self._labels: list[Plate] = []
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

    def _rebuild(self) -> None:
        groups: dict[tuple[int, bool, bool], tuple[QColor, list[QLineF], list[QPolygonF]]] = {}
        visible = [a for a in self.items() if a.isVisible()]
        for arrow in visible:
            colour = arrow.colour()
            key = (colour.rgba(), arrow.isSelected(), arrow.pending)
            entry = groups.get(key)
            if entry is None:
                entry = groups[key] = (colour, [], [])
            entry[1].append(arrow.line())
            entry[2].append(arrow.head_polygon())
        # Selected arrows last, so they are drawn on top.
        self._groups = sorted(((c, key[1], key[2], lines, heads)
                               for key, (c, lines, heads) in groups.items()),
                              key=lambda g: g[1])
        self._dense = len(visible) > LABEL_LIMIT
        if self._dense:
            for _c, _sel, _pend, lines, heads in self._groups:
                lines.extend(QLineF(h[0], h[i]) for h in heads for i in (1, 2))
        self._labels = [a.tag for a in visible
                        if not self._dense or a.isSelected() or a.pending or a.hovered]
        self._dirty = False

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        if self._dirty:
            self._rebuild()
        painter.save()
        if self._dense:
            painter.setRenderHint(QPainter.Antialiasing, False)
        for colour, selected, pending, lines, heads in self._groups:
            pen = QPen(colour, 4 if selected else 2)
            pen.setCosmetic(True)
            if pending:
                pen.setStyle(Qt.DashLine)
            painter.setPen(pen)
            if self._dense:  # lines already hold open chevron heads: one call
                painter.drawLines(lines)
                continue
            painter.drawLines(lines)
            painter.setPen(Qt.NoPen)
            painter.setBrush(colour)
            for head in heads:
                painter.drawConvexPolygon(head)
        painter.restore()
        if not self._labels:
            return
        world = painter.worldTransform()
        painter.save()
        painter.resetTransform()
        for tag in self._labels:
            at = world.map(tag.pos)
            painter.translate(at)
            tag.paint(painter)
            painter.translate(-at)
        painter.restore()
