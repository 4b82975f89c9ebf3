"""Canvas items of pending predictions: dashed violet boxes and dashed lines with the predicate
and score, each with its score on hover. They are not annotation: the predictions controller
draws them, finds them under a click or the pointer, and removes them."""

from __future__ import annotations

from PyQt5.QtCore import QLineF, QPointF, QRectF, Qt
from PyQt5.QtGui import QBrush, QColor, QPen, QTransform
from PyQt5.QtWidgets import (
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsRectItem,
    QGraphicsScene,
    QGraphicsSimpleTextItem,
)

PREDICTED = QColor(130, 50, 200)
Z_PREDICTED = 55  # above boxes and arrows, like carried boxes


def _tag(text: str, parent: QGraphicsItem, pos: QPointF) -> QGraphicsSimpleTextItem:
    """A screen-sized white-on-violet tag at ``pos`` (scene coordinates)."""
    tag = QGraphicsSimpleTextItem(text, parent)
    tag.setBrush(QBrush(QColor(255, 255, 255)))
    tag.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
    tag.setPos(pos)
    tag.setTransform(QTransform.fromTranslate(2, -18))
    plate = QGraphicsRectItem(tag.boundingRect().adjusted(-2, -1, 2, 1), tag)
    plate.setBrush(QBrush(PREDICTED))
    plate.setPen(QPen(Qt.PenStyle.NoPen))
    plate.setFlag(QGraphicsItem.GraphicsItemFlag.ItemStacksBehindParent)
    return tag


def _pen(width: float) -> QPen:
    pen = QPen(PREDICTED, width, Qt.PenStyle.DashLine)
    pen.setCosmetic(True)
    return pen


class PredictedBoxItem(QGraphicsRectItem):
    def __init__(self, index: int, label: str, score: float,
                 rect: tuple[float, float, float, float]) -> None:
        x1, y1, x2, y2 = rect
        super().__init__(QRectF(x1, y1, x2 - x1, y2 - y1))
        self.index = index
        self.setPen(_pen(2))
        self.setBrush(QBrush(QColor(130, 50, 200, 28)))
        self.setZValue(Z_PREDICTED)
        self.setAcceptHoverEvents(True)
        _tag(f"{label} {score:.2f} ?", self, QPointF(x1, y1))
        self.setToolTip(f"Predicted {label} (score {score:.3f}): click to accept, Del to "
                        "reject, Enter accepts all shown, Esc rejects all")


class PredictedRelationItem(QGraphicsLineItem):
    def __init__(self, index: int, predicate: str, text: str, score: float,
                 line: QLineF) -> None:
        super().__init__(line)
        self.index = index
        self.setPen(_pen(2))
        self.setZValue(Z_PREDICTED)
        self.setAcceptHoverEvents(True)
        # 40 % along from the subject: A -> B and B -> A share a line but not a tag
        _tag(f"{predicate} {score:.2f} ?", self, line.pointAt(0.4))  # the triple on hover
        self.setToolTip(f"Predicted {text} (score {score:.3f}): click to accept (with its "
                        "boxes), Del to reject")

    def shape(self):  # noqa: ANN201 - QPainterPath; a thin line needs a wider target to click
        from PyQt5.QtGui import QPainterPath, QPainterPathStroker

        path = QPainterPath(self.line().p1())
        path.lineTo(self.line().p2())
        stroker = QPainterPathStroker()
        stroker.setWidth(8)
        return stroker.createStroke(path)


def item_at(scene: QGraphicsScene, pos: QPointF) -> PredictedBoxItem | PredictedRelationItem | None:
    """The topmost pending prediction under ``pos`` (scene coordinates); a relation wins over
    the box it starts in, as it is the smaller target."""
    found = []
    for hit in scene.items(pos):
        item: QGraphicsItem | None = hit
        while item is not None and not isinstance(item, (PredictedBoxItem,
                                                         PredictedRelationItem)):
            item = item.parentItem()  # a tag or its plate
        if item is not None and item not in found:
            found.append(item)
    rels = [i for i in found if isinstance(i, PredictedRelationItem)]
    return rels[0] if rels else (found[0] if found else None)
