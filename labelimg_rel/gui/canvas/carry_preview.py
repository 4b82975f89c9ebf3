"""What carry-forward offers, drawn before it is accepted: the carried boxes (dashed green, their
labels above them) and the relations that Space or Enter would add (dashed green arrows with
their plates, as G's suggestions are drawn). Space marks a frame verified, so it must cover
only what the user saw: nothing is committed that this did not draw.

The preview's arrows are not scene items (a click on them must not reach the scene's
suggestion handling); a layer of their own paints them, and their plates are laid out with the
same rules as the canvas's (plate_layout.py), again after each zoom.
"""

from __future__ import annotations

from PyQt5.QtCore import QRectF, Qt
from PyQt5.QtGui import QBrush, QColor, QFont, QPen, QTransform
from PyQt5.QtWidgets import QGraphicsItem, QGraphicsRectItem, QGraphicsSimpleTextItem

from .arrow_layer import ArrowLayer
from .arrows import PENDING, RelationItem
from .canvas_layout import GAP_PX
from .plate_layout import place_plates
from .scene import AnnotationScene
from .view import CanvasView

Rect = tuple[int, int, int, int]
Z_PREVIEW = 50.0
LABEL_RISE_PX = 16  # the label plate sits this far above its box, in screen pixels


class CarryPreview:
    """Dashed boxes and pending arrows for a carried proposal; nothing in the document."""

    def __init__(self, scene: AnnotationScene, view: CanvasView) -> None:
        self.scene, self.view = scene, view
        self.boxes: list[QGraphicsRectItem] = []
        self.arrows: list[RelationItem] = []
        self._rects: list[Rect] = []
        # Items of earlier offers, kept (hidden, in the scene) and re-pointed at the next one:
        # Space on frame after frame offers the same few boxes, and building them anew (with
        # their labels, plates and arrows) cost a few ms per step.
        self._spare_boxes: list[QGraphicsRectItem] = []
        self._spare_arrows: list[RelationItem] = []
        self._font = QFont()
        self._font.setPixelSize(12)  # as the canvas's own labels and plates
        self._pen = QPen(PENDING, 2, Qt.PenStyle.DashLine)
        self._pen.setCosmetic(True)
        self.layer = ArrowLayer(lambda: self.arrows, self._lay_out_plates)
        self.layer.setZValue(Z_PREVIEW - 0.5)  # under the labels, as on the canvas
        view.zoom_changed.connect(self._zoomed)

    def show(self, boxes: list[tuple[str, Rect]], relations: list[tuple[int, str, int]]) -> None:
        """Draw ``boxes`` and the ``relations`` between them (indices into ``boxes``)."""
        self.clear()
        for label, (x1, y1, x2, y2) in boxes:
            item = self._spare_boxes.pop() if self._spare_boxes else self._new_box()
            item.setRect(QRectF(x1, y1, x2 - x1, y2 - y1))
            text = item.childItems()[0]
            assert isinstance(text, QGraphicsSimpleTextItem)  # made so by _new_box
            if text.text() != label + " ?":
                text.setText(label + " ?")
                plate = text.childItems()[0]
                assert isinstance(plate, QGraphicsRectItem)
                plate.setRect(text.boundingRect().adjusted(-2, -1, 2, 1))
            text.setPos(x1, y1)
            item.setVisible(True)
            self.boxes.append(item)
        self._rects = [rect for _label, rect in boxes]
        gap, head = self.scene.arrow_metrics()
        lanes: dict[tuple[int, int], int] = {}
        for k, (s, predicate, o) in enumerate(relations):
            arrow = self._spare_arrows.pop() if self._spare_arrows else \
                RelationItem(-(k + 1), self.layer)
            arrow.relation_id = -(k + 1)
            arrow.gap, arrow.head, arrow.pending = gap, head, True
            arrow.pair = (s, o)
            arrow.lane = lanes.get((s, o), 0)
            lanes[(s, o)] = arrow.lane + 1
            arrow.clear_placement()  # laid out anew for this offer
            arrow.set_text(predicate + " ?", False)
            arrow.tag.colour = QColor(0, 130, 50, 220)
            arrow.update_geometry(self._qrect(s), self._qrect(o))
            self.arrows.append(arrow)
        self.layer.view_scale = self.scene.view_scale
        self.layer.set_bounds(self.scene.sceneRect())
        if self.layer.scene() is not self.scene:
            self.scene.addItem(self.layer)
        self.layer.setVisible(True)
        self.layer.invalidate()

    def _new_box(self) -> QGraphicsRectItem:
        """A dashed box with its label (text on a plate), in the scene; placed by show()."""
        item = QGraphicsRectItem()
        item.setPen(self._pen)
        item.setBrush(QBrush(QColor(0, 150, 60, 30)))
        item.setZValue(Z_PREVIEW)
        text = QGraphicsSimpleTextItem("", item)
        text.setFont(self._font)
        text.setBrush(QBrush(QColor(255, 255, 255)))
        text.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        text.setTransform(QTransform.fromTranslate(2, -LABEL_RISE_PX))
        plate = QGraphicsRectItem(text.boundingRect().adjusted(-2, -1, 2, 1), text)
        plate.setBrush(QBrush(PENDING))
        plate.setPen(QPen(Qt.PenStyle.NoPen))
        plate.setFlag(QGraphicsItem.GraphicsItemFlag.ItemStacksBehindParent)
        self.scene.addItem(item)
        return item

    def _qrect(self, index: int) -> QRectF:
        x1, y1, x2, y2 = self._rects[index]
        return QRectF(x1, y1, x2 - x1, y2 - y1)

    def clear(self) -> None:
        """Nothing offered: the items are hidden and kept for the next offer (in reverse, so
        the next offer re-points them in the order they were made and stacked)."""
        for item in self.boxes:
            item.setVisible(False)
        self._spare_boxes.extend(b for b in reversed(self.boxes) if b.scene() is self.scene)
        self._spare_arrows.extend(reversed(self.arrows))
        if self.layer.isVisible():
            self.layer.setVisible(False)
        self.boxes, self.arrows, self._rects = [], [], []

    def shown_relations(self) -> list[tuple[int, str, int]]:
        """What the arrows on the canvas say, (subject index, predicate, object index): those
        whose plate found room at the current zoom."""
        self._lay_out_plates()
        return [(a.pair[0], a.tag.text().removesuffix(" ?"), a.pair[1]) for a in self.arrows
                if a.placed is not None]

    def box_rects(self) -> list[QRectF]:
        return [self._qrect(i) for i in range(len(self._rects))]

    def _zoomed(self, scale: float) -> None:
        if self.arrows:
            self.layer.view_scale = scale
            for arrow in self.arrows:
                arrow.laid_out = False
                arrow.zoom_changed()
            self.layer.invalidate()

    def _lay_out_plates(self) -> None:
        """Plates clear of each other and of the carried labels, at the current zoom."""
        if not self.arrows or all(a.laid_out for a in self.arrows):
            return
        s = self.layer.view_scale if self.layer.view_scale > 0 else 1.0
        labels = [(x1, y1 - LABEL_RISE_PX / s, x1 + item.childItems()[0].boundingRect().width() / s,
                   y1) for item, (x1, y1, _x2, _y2) in zip(self.boxes, self._rects, strict=True)]
        image = self.scene.image_rect()
        bounds = None if image.isEmpty() else (image.left(), image.top(), image.right(),
                                                image.bottom())
        order = sorted(self.arrows, key=lambda a: a.line().length())
        placed = place_plates([(a.line().x1(), a.line().y1(), a.line().x2(), a.line().y2())
                               for a in order],
                              [(a.tag.rect.width() / s, a.tag.rect.height() / s) for a in order],
                              labels, bounds, GAP_PX / s)
        for arrow, rect in zip(order, placed, strict=True):
            arrow.set_placement(None if rect is None else
                                QRectF(rect[0], rect[1], rect[2] - rect[0], rect[3] - rect[1]))
