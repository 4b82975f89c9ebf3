"""Canvas items: boxes and the screen-sized label tags they carry (arrows: arrows.py).

Items display the model; they never change it. Gestures (move, resize) end in a command that the
scene pushes, and the model's answer comes back through the document's signals.
"""

from __future__ import annotations

import math
import zlib
from collections.abc import Callable

from PyQt5.QtCore import QPointF, QRectF, Qt
from PyQt5.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPen, QPolygonF, QStaticText
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsRectItem, QStyleOptionGraphicsItem, QWidget

HANDLE_PX = 7.0  # half-size of a resize handle, in screen pixels
Z_BOX, Z_ARROW, Z_TAG = 1.0, 2.0, 3.0
ARROW_GLYPH_PX = 12  # room for the direction mark on an arrow's plate
MARK_PEN_PX = 1.6


def label_colour(label: str, known: list[str]) -> QColor:
    """Distinct hues for the predefined classes (by position), a stable hash hue for others."""
    if label in known:
        hue = (known.index(label) * 0.618034 + 0.02) % 1.0
    else:
        hue = (zlib.crc32(label.encode("utf-8")) % 1000) / 1000.0
    return QColor.fromHsvF(hue, 0.85, 0.95)


_DARK, _NO_TEXT, _NO_RECT, _ORIGIN = QColor(40, 40, 40), QStaticText(), QRectF(), QPointF()


class Plate:
    """Text on a filled plate, measured and laid out once, drawn at a fixed screen size.

    An arrow's plate (``direction``) also carries a small arrow (shaft and open head) pointing
    along its arrow, so the plates of A->B and B->A side by side still say which way each one
    reads. Not a filled triangle: one this small has no clear axis, and on a diagonal arrow
    it reads as a down or left pointer.
    """

    _font: QFont | None = None
    # (text, centred, direction) -> laid out text, (x, y, w, h), rect, text origin
    _shapes: dict[tuple[str, bool, bool],
                  tuple[QStaticText, tuple[float, float, float, float], QRectF, QPointF]] = {}
    # (fill rgba, outline rgba) -> (border pen, ink, mark pen): plates are painted every frame,
    # and a frame has a handful of fills, so the pens are made once, not per plate and paint.
    _styles: dict[tuple[int, int | None], tuple[QPen, QColor, QPen]] = {}

    def __init__(self, text: str = "", colour: QColor | None = None,
                 centred: bool = False, direction: bool = False) -> None:
        if Plate._font is None:
            Plate._font = QFont()
            Plate._font.setPixelSize(12)
        # Shared blanks until set (never changed in place, only replaced): G makes 870
        # plates at once, and five Qt values each were a third of the cost.
        self.colour = colour or _DARK
        self.centred = centred
        self.direction = direction
        self.angle = 0.0  # the arrow's direction in screen coordinates (radians), if direction
        self.outline: QColor | None = None  # focus emphasis
        self._text: str | None = None
        self._static = _NO_TEXT
        self.rect = _NO_RECT
        self.box = (0.0, 0.0, 0.0, 0.0)  # rect as floats (arrow bounds read it per arrow)
        self.pos = _ORIGIN  # where it is anchored, in scene coordinates (arrow labels)
        self._text_at = _ORIGIN  # the text's top-left, set with the text
        self._glyph: tuple[float, QPolygonF] | None = None  # (angle, mark) last drawn
        if text:
            self.set_text(text)

    def set_text(self, text: str) -> bool:
        if text == self._text:
            return False
        self._text = text
        key = (text, self.centred, self.direction)
        shaped = Plate._shapes.get(key)
        if shaped is None:  # thousands of arrows share a handful of predicates
            shaped = self._shape(text)
            if len(Plate._shapes) < 10_000:
                Plate._shapes[key] = shaped
        self._static, self.box, self.rect, self._text_at = shaped
        self._glyph = None
        return True

    def _shape(self, text: str) -> tuple[QStaticText, tuple[float, float, float, float], QRectF,
                                         QPointF]:
        """The text laid out, the plate's (x, y, w, h) and rect, and where the text starts:
        kept per (text, centred, direction), as QStaticText.size() alone cost 20 us a plate
        and Enter on 870 suggestions relabels 870 plates. The rect and point are shared:
        never changed in place."""
        font = Plate._font
        assert font is not None  # made by the first Plate()
        static = QStaticText(text)
        static.prepare(font=font)
        fm = QFontMetricsF(font)
        w, h = fm.horizontalAdvance(text) + 8, fm.height() + 2
        if self.direction:
            w += ARROW_GLYPH_PX
        box = (-w / 2, -h / 2, w, h) if self.centred else (0.0, -h, w, h)
        rect = QRectF(*box)
        text_rect = QRectF(rect)
        if self.direction:
            text_rect.setLeft(rect.left() + ARROW_GLYPH_PX - 2)
        size = static.size()
        at = QPointF(text_rect.center().x() - size.width() / 2,
                     text_rect.center().y() - size.height() / 2)
        return static, box, rect, at

    def text(self) -> str:
        return self._text or ""

    @staticmethod
    def measure(text: str, direction: bool = False) -> tuple[float, float]:
        """The plate size of ``text`` in screen pixels, without making a plate item."""
        probe = Plate(text, direction=direction)
        return probe.rect.width(), probe.rect.height()

    def scenePos(self) -> QPointF:  # noqa: N802 - same name as on graphics items
        return self.pos

    def text_colour(self, fill: QColor | None = None) -> QColor:
        dark = (fill or self.colour).lightnessF() < 0.6
        return QColor(Qt.GlobalColor.white if dark else Qt.GlobalColor.black)

    def _style(self, fill: QColor) -> tuple[QPen, QColor, QPen]:
        key = (fill.rgba(), self.outline.rgba() if self.outline is not None else None)
        style = Plate._styles.get(key)
        if style is None:
            ink = self.text_colour(fill)
            white = ink == QColor(Qt.GlobalColor.white)
            halo = QColor(Qt.GlobalColor.black if white else Qt.GlobalColor.white)
            halo.setAlpha(170)
            mark = QPen(ink, MARK_PEN_PX, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap,
                        Qt.PenJoinStyle.RoundJoin)
            style = (QPen(self.outline or halo, 2 if self.outline else 1), ink, mark)
            if len(Plate._styles) < 1000:
                Plate._styles[key] = style
        return style

    def _mark(self) -> QPolygonF:
        """The direction mark at the plate's left end, pointing along ``angle``: one open
        polyline, head barb - tip - other barb - tip - tail (the shaft)."""
        if self._glyph is None or self._glyph[0] != self.angle:
            c = QPointF(self.rect.left() + ARROW_GLYPH_PX / 2 + 1, self.rect.center().y())
            a, half, barb = self.angle, ARROW_GLYPH_PX * 0.45, ARROW_GLYPH_PX * 0.36
            tip = QPointF(c.x() + half * math.cos(a), c.y() + half * math.sin(a))
            tail = QPointF(c.x() - half * math.cos(a), c.y() - half * math.sin(a))
            barbs = [QPointF(tip.x() - barb * math.cos(a + da), tip.y() - barb * math.sin(a + da))
                     for da in (0.55, -0.55)]
            self._glyph = (a, QPolygonF([barbs[0], tip, barbs[1], tip, tail]))
        return self._glyph[1]

    @staticmethod
    def font() -> QFont:
        assert Plate._font is not None  # made by the first Plate()
        return Plate._font

    def parts(self, at: QPointF, fill: QColor | None = None) -> tuple[
            QPen, QColor, QRectF, QPen, QPolygonF | None, QColor, QPointF, QStaticText]:
        """What paint() draws, placed at device point ``at``: border pen, fill, rect, mark pen,
        mark (None without one), ink, text origin and text (the arrow layer draws many plates
        phase by phase)."""
        fill = fill or self.colour
        pen, ink, mark_pen = self._style(fill)
        mark = self._mark().translated(at) if self.direction else None
        return (pen, fill, self.rect.translated(at), mark_pen, mark, ink, self._text_at + at,
                self._static)

    def paint(self, painter: QPainter, fill: QColor | None = None) -> None:
        """Draw at the painter's origin, in device pixels (``fill`` overrides the colour)."""
        fill = fill or self.colour
        pen, ink, mark = self._style(fill)
        painter.setPen(pen)
        painter.setBrush(fill)
        painter.drawRect(self.rect)
        if self.direction:
            painter.setPen(mark)
            painter.drawPolyline(self._mark())
        painter.setPen(ink)
        assert Plate._font is not None  # made by the first Plate()
        painter.setFont(Plate._font)
        painter.drawStaticText(self._text_at, self._static)


class LabelTag(QGraphicsItem):
    """A box's label plate: keeps its screen size at every zoom.

    A top-level item its box keeps beside itself (not a child), so it is drawn above the
    arrows: a child can never rise above the items its parent is below."""

    def __init__(self, parent: QGraphicsItem | None = None, text: str = "",
                 colour: QColor | None = None) -> None:
        super().__init__(parent)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setZValue(Z_TAG)
        self.plate = Plate(text, colour)

    @property
    def colour(self) -> QColor:
        return self.plate.colour

    @colour.setter
    def colour(self, value: QColor) -> None:
        self.plate.colour = value
        self.update()

    def set_text(self, text: str) -> None:
        old = QRectF(self.plate.rect)
        if self.plate.set_text(text):
            if self.plate.rect != old:
                self.prepareGeometryChange()
            self.update()

    def text(self) -> str:
        return self.plate.text()

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt's name
        return self.plate.rect

    def paint(self, painter: QPainter | None, option: QStyleOptionGraphicsItem | None,
              widget: QWidget | None = None) -> None:
        assert painter is not None
        self.plate.paint(painter)


class BoxItem(QGraphicsRectItem):
    """A box. Position is the top-left corner in image pixels; rect is (0, 0, w, h)."""

    # From this many boxes on, the scene paints boxes and labels from cached pixmaps: a repaint
    # (hover, drag) then blits instead of calling back into Python per item. Below it the cache
    # costs more than it saves: each new image's first frame would render a pixmap per item.
    CACHE_MIN_BOXES = 40

    def __init__(self, box_id: int, colour: QColor) -> None:
        self._bounds: QRectF | None = None
        super().__init__()
        self.box_id = box_id
        flag = QGraphicsItem.GraphicsItemFlag
        self.setFlags(QGraphicsItem.GraphicsItemFlags(flag.ItemIsSelectable)
                      | flag.ItemIsMovable | flag.ItemSendsGeometryChanges)
        self.setZValue(Z_BOX)
        self.setAcceptHoverEvents(True)
        self.bounds = QRectF()  # the image rect, set by the scene
        self.view_scale = 1.0
        self.tag = LabelTag()  # joins the box's scene (itemChange), follows its position
        self._tag_offset = QPointF()
        self.role = ""  # "S" / "O" while picked as subject / object of the next relation
        self.full_text = ""
        self.short = False  # the layout found room only for "#id"
        self.label_hidden = False  # the layout found no room at all: shown on hover
        self.hovered = False
        # set by the scene: called with (box id, entered)
        self.on_hover: Callable[[int, bool], None] | None = None
        self._resize_corner: int | None = None
        self._press_rect: tuple[int, int, int, int] | None = None
        # set by the scene: called live while dragging, and with the final rect on release
        self.on_moved: Callable[[int], None] | None = None
        self.on_edited: Callable[[int, tuple[int, int, int, int], str], None] | None = None
        self.set_colour(colour)

    def set_cached(self, on: bool) -> None:
        """Paint the box and its label from cached pixmaps, or directly (CACHE_MIN_BOXES)."""
        cache = QGraphicsItem.CacheMode
        mode = cache.DeviceCoordinateCache if on else cache.NoCache
        if self.cacheMode() != mode:
            self.setCacheMode(mode)
            self.tag.setCacheMode(mode)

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
        self.full_text = f"{prefix}{label} #{self.box_id}"
        self._show_text()

    def short_text(self) -> str:
        return {"S": "S ", "O": "O "}.get(self.role, "") + f"#{self.box_id}"

    def _show_text(self) -> None:
        self.tag.set_text(self.short_text() if self.short and not self.hovered
                          else self.full_text)
        self.tag.setVisible(self.isVisible() and (self.hovered or not self.label_hidden))
        self.tag.setZValue(Z_TAG + (1 if self.hovered else 0))

    def place_label(self, rect: tuple[float, float, float, float] | None, short: bool) -> None:
        """Put the label where the layout says (scene rect), shortened, or hide it."""
        self.short, self.label_hidden = short, rect is None
        if rect is not None:
            self._tag_offset = QPointF(rect[0] - self.pos().x(), rect[3] - self.pos().y())
            self.tag.setPos(self.pos() + self._tag_offset)
        self._show_text()

    def hoverEnterEvent(self, event) -> None:  # noqa: N802, ANN001
        self.hovered = True
        self._show_text()
        if self.on_hover:
            self.on_hover(self.box_id, True)
        super().hoverEnterEvent(event)

    def hoverLeaveEvent(self, event) -> None:  # noqa: N802, ANN001
        self.hovered = False
        self._show_text()
        if self.on_hover:
            self.on_hover(self.box_id, False)
        super().hoverLeaveEvent(event)

    # -- painting ---------------------------------------------------------------------------
    def paint(self, painter: QPainter | None, option: QStyleOptionGraphicsItem | None,
              widget: QWidget | None = None) -> None:
        assert painter is not None
        selected = self.isSelected() or bool(self.role)
        pen = QPen(self.colour, 3 if selected else 2)
        pen.setCosmetic(True)
        if self.role == "O":
            pen.setStyle(Qt.PenStyle.DashLine)
        painter.setPen(pen)
        painter.setBrush(self.brush())
        painter.drawRect(self.rect())
        if self.isSelected():
            s = HANDLE_PX / self.view_scale
            painter.setBrush(Qt.GlobalColor.white)
            for c in self._corners():
                painter.drawRect(QRectF(c.x() - s, c.y() - s, 2 * s, 2 * s))

    def set_view_scale(self, scale: float) -> None:
        """The view's zoom, pushed by the scene: handles keep their size on screen."""
        if scale > 0 and scale != self.view_scale:
            self.prepareGeometryChange()
            self.view_scale = scale
            self._bounds = None

    def _corners(self) -> list[QPointF]:
        r = self.rect()
        return [r.topLeft(), r.topRight(), r.bottomRight(), r.bottomLeft()]

    def setRect(self, *rect) -> None:  # type: ignore[override]  # noqa: N802, ANN002
        super().setRect(*rect)  # asks for the old bounds first (prepareGeometryChange)
        self._bounds = None

    def boundingRect(self) -> QRectF:  # noqa: N802 - room for the handles
        """Kept until the rect or the zoom changes: Qt asks for it several times per item and
        paint (900 calls into Python per frame of 300 boxes)."""
        if self._bounds is None:
            m = HANDLE_PX / self.view_scale + 2
            self._bounds = self.rect().adjusted(-m, -m, m, m)
        return self._bounds

    def corner_at(self, local: QPointF) -> int | None:
        if not self.isSelected():
            return None
        s = HANDLE_PX / self.view_scale
        for i, c in enumerate(self._corners()):
            if abs(c.x() - local.x()) <= s and abs(c.y() - local.y()) <= s:
                return i
        return None

    # -- gestures ---------------------------------------------------------------------------
    def itemChange(self, change: QGraphicsItem.GraphicsItemChange, value):  # noqa: N802, ANN001, ANN201
        changed = QGraphicsItem.GraphicsItemChange
        if change == changed.ItemPositionChange and not self.bounds.isNull():
            r = self.rect()
            x = min(max(value.x(), self.bounds.left()), self.bounds.right() - r.width())
            y = min(max(value.y(), self.bounds.top()), self.bounds.bottom() - r.height())
            return QPointF(round(x), round(y))
        if change == changed.ItemPositionHasChanged:
            self.tag.setPos(self.pos() + self._tag_offset)
            if self.on_moved:
                self.on_moved(self.box_id)
        elif change == changed.ItemSceneHasChanged:
            old = self.tag.scene()
            if old is not None and old is not value:
                old.removeItem(self.tag)
            if value is not None and self.tag.scene() is None:
                value.addItem(self.tag)
                self.tag.setPos(self.pos() + self._tag_offset)
        elif change == changed.ItemVisibleHasChanged:
            self._show_text()
        return super().itemChange(change, value)

    def mousePressEvent(self, event) -> None:  # noqa: N802, ANN001
        self._press_rect = self.model_rect_now()
        left = event.button() == Qt.MouseButton.LeftButton
        self._resize_corner = self.corner_at(event.pos()) if left else None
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

    def cancel_edit(self) -> bool:
        """Esc during a move or resize: back to where the gesture started, nothing pushed."""
        if self._press_rect is None:
            return False
        rect, self._press_rect, self._resize_corner = self._press_rect, None, None
        self.prepareGeometryChange()
        self.set_model_rect(rect)
        return True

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

