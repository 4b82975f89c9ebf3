"""Canvas items: boxes, relation arrows and the screen-sized label tags they carry.

Items display the model; they never change it. Gestures (move, resize) end in a command that the
scene pushes, and the model's answer comes back through the document's signals.
"""

from __future__ import annotations

import math
import zlib

from PyQt5.QtCore import QLineF, QPointF, QRectF, Qt
from PyQt5.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, \
    QPainterPathStroker, QPen, QPolygonF
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsObject, QGraphicsRectItem, \
    QStyleOptionGraphicsItem, QWidget

HANDLE_PX = 7.0  # half-size of a resize handle, in screen pixels
Z_BOX, Z_ARROW, Z_TAG = 1.0, 2.0, 3.0


def label_colour(label: str, known: list[str]) -> QColor:
    """Distinct hues for the predefined classes (by position), a stable hash hue for others."""
    if label in known:
        hue = (known.index(label) * 0.618034 + 0.02) % 1.0
    else:
        hue = (zlib.crc32(label.encode("utf-8")) % 1000) / 1000.0
    return QColor.fromHsvF(hue, 0.85, 0.95)


class LabelTag(QGraphicsItem):
    """Text on a filled plate that keeps its screen size at every zoom (cached metrics)."""

    def __init__(self, parent: QGraphicsItem, text: str = "", colour: QColor | None = None) -> None:
        super().__init__(parent)
        self.setFlag(QGraphicsItem.ItemIgnoresTransformations)
        self.setAcceptedMouseButtons(Qt.NoButton)
        self.setZValue(Z_TAG)
        self._font = QFont()
        self._font.setPixelSize(12)
        self._text = ""
        self._rect = QRectF()
        self.colour = colour or QColor(40, 40, 40)
        self.anchor_centre = False
        self.set_text(text)

    def set_text(self, text: str) -> None:
        if text == self._text:
            return
        self.prepareGeometryChange()
        self._text = text
        fm = QFontMetricsF(self._font)
        w, h = fm.horizontalAdvance(text) + 8, fm.height() + 2
        self._rect = QRectF(-w / 2, -h / 2, w, h) if self.anchor_centre else QRectF(0, -h, w, h)

    def set_centred(self, centred: bool) -> None:
        self.anchor_centre = centred
        text, self._text = self._text, ""
        self.set_text(text)

    def text(self) -> str:
        return self._text

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt's name
        return self._rect

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        painter.setPen(Qt.NoPen)
        painter.setBrush(self.colour)
        painter.drawRect(self._rect)
        painter.setPen(Qt.white if self.colour.lightnessF() < 0.6 else Qt.black)
        painter.setFont(self._font)
        painter.drawText(self._rect, Qt.AlignCenter, self._text)


class BoxItem(QGraphicsRectItem):
    """A box. Position is the top-left corner in image pixels; rect is (0, 0, w, h)."""

    def __init__(self, box_id: int, colour: QColor) -> None:
        super().__init__()
        self.box_id = box_id
        self.setFlags(QGraphicsItem.ItemIsSelectable | QGraphicsItem.ItemIsMovable
                      | QGraphicsItem.ItemSendsGeometryChanges)
        self.setZValue(Z_BOX)
        self.setAcceptHoverEvents(True)
        self.bounds = QRectF()  # the image rect, set by the scene
        self.tag = LabelTag(self)
        self.role = ""  # "S" / "O" while picked as subject / object of the next relation
        self.flagged = False
        self._resize_corner: int | None = None
        self._press_rect: tuple[int, int, int, int] | None = None
        self.on_moved = None  # set by the scene: called live while dragging
        self.on_edited = None  # set by the scene: called with the final rect on release
        self.set_colour(colour)

    # -- geometry ---------------------------------------------------------------------------
    def set_model_rect(self, rect: tuple[int, int, int, int]) -> None:
        x1, y1, x2, y2 = rect
        self.setPos(QPointF(x1, y1))
        self.setRect(QRectF(0, 0, x2 - x1, y2 - y1))

    def scene_rect_now(self) -> QRectF:
        return self.mapRectToScene(self.rect())

    def model_rect_now(self) -> tuple[int, int, int, int]:
        r = self.scene_rect_now().normalized()
        return (round(r.left()), round(r.top()), round(r.right()), round(r.bottom()))

    def set_colour(self, colour: QColor) -> None:
        self.colour = colour
        pen = QPen(colour, 2)
        pen.setCosmetic(True)
        self.setPen(pen)
        fill = QColor(colour)
        fill.setAlpha(28)
        self.setBrush(QBrush(fill))
        self.tag.colour = colour

    def set_text(self, label: str) -> None:
        prefix = {"S": "subject: ", "O": "object: "}.get(self.role, "")
        self.tag.set_text(f"{prefix}{label} #{self.box_id}")
        self.tag.setPos(0, 0)

    # -- painting ---------------------------------------------------------------------------
    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        selected = self.isSelected() or bool(self.role)
        pen = QPen(self.colour, 3 if selected else 2)
        pen.setCosmetic(True)
        if self.role == "O":
            pen.setStyle(Qt.DashLine)
        painter.setPen(pen)
        painter.setBrush(self.brush())
        painter.drawRect(self.rect())
        if self.isSelected():
            scale = self._screen_scale()
            s = HANDLE_PX / scale
            painter.setBrush(Qt.white)
            for c in self._corners():
                painter.drawRect(QRectF(c.x() - s, c.y() - s, 2 * s, 2 * s))

    def _screen_scale(self) -> float:
        views = self.scene().views() if self.scene() else []
        return views[0].transform().m11() if views else 1.0

    def _corners(self) -> list[QPointF]:
        r = self.rect()
        return [r.topLeft(), r.topRight(), r.bottomRight(), r.bottomLeft()]

    def boundingRect(self) -> QRectF:  # noqa: N802 - room for the handles
        m = HANDLE_PX / max(self._screen_scale(), 1e-6) + 2
        return self.rect().adjusted(-m, -m, m, m)

    def corner_at(self, local: QPointF) -> int | None:
        if not self.isSelected():
            return None
        s = HANDLE_PX / max(self._screen_scale(), 1e-6)
        for i, c in enumerate(self._corners()):
            if abs(c.x() - local.x()) <= s and abs(c.y() - local.y()) <= s:
                return i
        return None

    # -- gestures ---------------------------------------------------------------------------
    def itemChange(self, change: QGraphicsItem.GraphicsItemChange, value):  # noqa: N802, ANN001, ANN201
        if change == QGraphicsItem.ItemPositionChange and not self.bounds.isNull():
            r = self.rect()
            x = min(max(value.x(), self.bounds.left()), self.bounds.right() - r.width())
            y = min(max(value.y(), self.bounds.top()), self.bounds.bottom() - r.height())
            return QPointF(round(x), round(y))
        if change == QGraphicsItem.ItemPositionHasChanged and self.on_moved:
            self.on_moved(self.box_id)
        return super().itemChange(change, value)

    def mousePressEvent(self, event) -> None:  # noqa: N802, ANN001
        self._press_rect = self.model_rect_now()
        self._resize_corner = self.corner_at(event.pos()) if event.button() == Qt.LeftButton \
            else None
        if self._resize_corner is None:
            super().mousePressEvent(event)
        else:
            event.accept()

    def mouseMoveEvent(self, event) -> None:  # noqa: N802, ANN001
        if self._resize_corner is None:
            super().mouseMoveEvent(event)
            return
        p = event.scenePos()
        p = QPointF(min(max(p.x(), self.bounds.left()), self.bounds.right()),
                    min(max(p.y(), self.bounds.top()), self.bounds.bottom()))
        r = self.scene_rect_now()
        opposite = [r.bottomRight(), r.bottomLeft(), r.topLeft(), r.topRight()][self._resize_corner]
        new = QRectF(opposite, p).normalized()
        self._resize_corner = self._corner_of(new, p)
        self.prepareGeometryChange()
        self.setPos(new.topLeft())
        self.setRect(QRectF(0, 0, new.width(), new.height()))
        if self.on_moved:
            self.on_moved(self.box_id)

    @staticmethod
    def _corner_of(rect: QRectF, p: QPointF) -> int:
        left = abs(p.x() - rect.left()) <= abs(p.x() - rect.right())
        top = abs(p.y() - rect.top()) <= abs(p.y() - rect.bottom())
        return {(True, True): 0, (False, True): 1, (False, False): 2, (True, False): 3}[(left, top)]

    def mouseReleaseEvent(self, event) -> None:  # noqa: N802, ANN001
        resized = self._resize_corner is not None
        self._resize_corner = None
        if not resized:
            super().mouseReleaseEvent(event)
        new = self.model_rect_now()
        if self._press_rect is not None and new != self._press_rect and self.on_edited:
            self.on_edited(self.box_id, new, "Resize box" if resized else "Move box")
        self._press_rect = None


def border_point(rect: QRectF, inside: QPointF, towards: QPointF) -> QPointF:
    """Where the ray from ``inside`` towards ``towards`` leaves ``rect``."""
    dx, dy = towards.x() - inside.x(), towards.y() - inside.y()
    ts = []
    if dx:
        ts += [(rect.left() - inside.x()) / dx, (rect.right() - inside.x()) / dx]
    if dy:
        ts += [(rect.top() - inside.y()) / dy, (rect.bottom() - inside.y()) / dy]
    t = min((t for t in ts if t > 0), default=0.0)
    return QPointF(inside.x() + dx * t, inside.y() + dy * t)


class RelationItem(QGraphicsObject):
    """A directed arrow subject -> object, border to border, with the predicate written on it.

    ``lane`` offsets the arrow to the right of its direction, so A->B and B->A (and several
    predicates between one pair) run side by side instead of on top of each other.
    """

    def __init__(self, relation_id: int) -> None:
        super().__init__()
        self.relation_id = relation_id
        self.setFlag(QGraphicsItem.ItemIsSelectable)
        self.setZValue(Z_ARROW)
        self.tag = LabelTag(self)
        self.tag.set_centred(True)
        self.lane = 0
        self.pair = (0, 0)  # (subject id, object id) as last drawn
        self.gap = 10.0
        self.head = 14.0
        self.colour = QColor(20, 20, 20)
        self.pending = False
        self.flagged = False
        self.in_issue = False  # named by a review issue: drawn in the warning colour
        self._path = QPainterPath()
        self._shape = QPainterPath()
        self._line = QLineF()

    def set_text(self, text: str, flagged: bool) -> None:
        self.flagged = flagged
        self.tag.set_text(("⚠ " if flagged else "") + text)
        self.tag.colour = QColor(200, 120, 0) if flagged else QColor(30, 30, 30, 220)
        self.update()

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
        if QLineF(p1, p2).length() < self.head or QLineF(start, p2).length() < QLineF(start, p1).length():
            p1, p2 = start, end  # overlapping boxes: centre to centre
        self.prepareGeometryChange()
        self._line = QLineF(p1, p2)
        path = QPainterPath(p1)
        path.lineTo(p2)
        angle = math.atan2(p2.y() - p1.y(), p2.x() - p1.x())
        h = self.head
        left = QPointF(p2.x() - h * math.cos(angle - 0.4), p2.y() - h * math.sin(angle - 0.4))
        right = QPointF(p2.x() - h * math.cos(angle + 0.4), p2.y() - h * math.sin(angle + 0.4))
        path.addPolygon(QPolygonF([p2, left, right, p2]))
        self._path = path
        stroker = QPainterPathStroker()
        stroker.setWidth(self.gap * 0.9)  # narrower than a lane: neighbours never overlap
        self._shape = stroker.createStroke(path)
        # Put the text nearer the subject so the labels of A->B and B->A do not overlap.
        self.tag.setPos(self._line.pointAt(0.38))

    def line(self) -> QLineF:
        return self._line

    def boundingRect(self) -> QRectF:  # noqa: N802
        return self._shape.boundingRect()

    def shape(self) -> QPainterPath:
        return self._shape

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        colour = QColor(0, 120, 255) if self.isSelected() else self.colour
        if (self.flagged or self.in_issue) and not self.isSelected():
            colour = QColor(220, 120, 0)
        pen = QPen(colour, 4 if self.isSelected() else 2)
        pen.setCosmetic(True)
        if self.pending:
            pen.setStyle(Qt.DashLine)
        painter.setPen(pen)
        painter.setBrush(colour)
        painter.drawPath(self._path)
