"""Relation arrows: one selectable item per relation for hit-testing (the arrow layer,
arrow_layer.py, paints them all).

RelationItem paints nothing (ItemHasNoContents) and only answers Qt's questions about shape and
selection; its geometry (border to border, in its lane, with its head and plate home) is kept in
plain floats as well, for the layer and the plate layout. A pending suggestion is a RelationItem
that never joins the scene (pending_hits.py points at it).

Plates go where the scene's plate layout put them (plate_layout.py: no two overlap, none covers
a box label); a plate pushed off its arrow gets a thin leader back to it, one with no room is
hidden until its arrow is hovered or selected. While a box is focused (hovered or selected) its
outgoing and incoming arrows take their own colours and the rest are dimmed. Every arrow is
drawn over a contrasting halo, so the warning colour reads on any background.
"""

from __future__ import annotations

import math
from typing import Protocol, cast

from PyQt5.QtCore import QLineF, QPointF, QRectF
from PyQt5.QtGui import QColor, QPainter, QPainterPath, QPainterPathStroker, QPolygonF
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsObject, QStyleOptionGraphicsItem, QWidget

from .items import Z_ARROW, Plate

Box = tuple[float, float, float, float]  # x, y, width, height
LABEL_LIMIT = 400
SELECTED, WARNING, PENDING = QColor(0, 120, 255), QColor(255, 140, 0), QColor(0, 150, 60)
NORMAL = QColor(20, 20, 20)
OUTGOING, INCOMING = QColor(0, 90, 230), QColor(200, 0, 170)  # of the focused box
PLATE_FILL = QColor(30, 30, 30, 225)
DIM_ALPHA = 50
LEADER_MIN_PX = 3.0  # a plate further than this from its arrow gets a leader line


_ORIGIN, _NO_LINE, _NO_HEAD, _NO_RECT = QPointF(), QLineF(), QPolygonF(), QRectF()


class Layer(Protocol):
    """What an arrow asks of the layer that paints it (arrow_layer.ArrowLayer)."""

    view_scale: float

    def invalidate(self) -> None: ...


class RelationItem(QGraphicsObject):
    """A directed arrow subject -> object, border to border, with the predicate written on it.

    ``lane`` offsets the arrow to the right of its direction, so A->B and B->A (and several
    predicates between one pair) run side by side instead of on top of each other.
    """

    def __init__(self, relation_id: int, layer: Layer | None = None) -> None:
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
        self._barbs: tuple[float, float, float, float] | None = None  # the head's back corners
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
        self._barbs = (p2x - h * math.cos(angle - 0.4), p2y - h * math.sin(angle - 0.4),
                       p2x - h * math.cos(angle + 0.4), p2y - h * math.sin(angle + 0.4))
        b1x, b1y, b2x, b2y = self._barbs
        self._head_polygon = QPolygonF([QPointF(p2x, p2y), QPointF(b1x, b1y),
                                        QPointF(b2x, b2y)])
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
            if self._barbs is None:
                self._chevron = []
            else:  # from the floats: indexing the QPolygonF cost 70 us an arrow
                x, y = self._xy[2], self._xy[3]
                b1x, b1y, b2x, b2y = self._barbs
                self._chevron = [QLineF(x, y, b1x, b1y), QLineF(x, y, b2x, b2y)]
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


def _xywh(r: QRectF) -> Box:
    """(x, y, w, h) of ``r`` in one call (PyQt types getRect's out-values as optional)."""
    return cast(Box, r.getRect())


def _length(dx: float, dy: float) -> float:
    """QLineF.length()'s arithmetic (not math.hypot's, which rounds differently)."""
    return math.sqrt(dx * dx + dy * dy)


def _exit(rect: Box, x: float, y: float, tx: float, ty: float
          ) -> tuple[float, float]:
    """Where the ray from (x, y) towards (tx, ty) leaves ``rect`` (x, y, w, h), or (x, y)
    itself when it starts outside."""
    left, top, w, h = rect
    right, bottom = left + w, top + h
    if not (left <= x <= right and top <= y <= bottom):
        return x, y
    dx, dy = tx - x, ty - y
    t = math.inf  # the nearest positive edge crossing, without lists (G asks 1,740 times)
    if dx:
        for v in ((left - x) / dx, (right - x) / dx):
            if 0 < v < t:
                t = v
    if dy:
        for v in ((top - y) / dy, (bottom - y) / dy):
            if 0 < v < t:
                t = v
    if t == math.inf:
        t = 0.0
    return x + dx * t, y + dy * t
