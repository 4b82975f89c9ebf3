"""Pointing at pending suggestions, which are not scene items (the arrow layer draws them).

G on 30 boxes suggests 870 relations; as one QGraphicsItem each, building, indexing and later
removing them took most of the key. So a pending arrow is a RelationItem that never joins the
scene: Qt does not hit-test it, hover it or show its tooltip, and this mixin of AnnotationScene
does, from the arrow's own geometry (its line, head and plate). Accepting one adds that very
item to the scene as the relation's arrow.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from PyQt5.QtCore import QPointF, Qt
from PyQt5.QtWidgets import QGraphicsSceneHelpEvent, QToolTip

from ...view_state import Pair, Suggestions
from .arrow_layer import ArrowLayer
from .arrows import RelationItem

if TYPE_CHECKING:
    from ..document import AnnotationDocument


def _near_line(arrow: RelationItem, p: QPointF) -> float | None:
    """Distance from ``p`` to the arrow's line when within its clickable width (as wide as a
    scene arrow's shape), or inside its head; else None."""
    line = arrow.line()
    x, y = p.x(), p.y()
    x1, y1, x2, y2 = line.x1(), line.y1(), line.x2(), line.y2()
    dx, dy = x2 - x1, y2 - y1
    n = dx * dx + dy * dy
    t = 0.0 if n < 1e-12 else min(max(((x - x1) * dx + (y - y1) * dy) / n, 0.0), 1.0)
    d = math.hypot(x - (x1 + dx * t), y - (y1 + dy * t))
    if d <= arrow.gap * 0.45:
        return d
    if arrow.head_polygon().containsPoint(p, Qt.FillRule.OddEvenFill):
        return 0.0
    return None


class PendingPointer:
    """Hit-testing, hover and tooltips of the scene's pending arrows."""

    pending_items: dict[Pair, RelationItem]
    arrow_layer: ArrowLayer
    suggestions: Suggestions
    doc: AnnotationDocument
    _hovered_pending: RelationItem | None

    def pending_at(self, pos: QPointF) -> RelationItem | None:
        """The visible pending arrow under ``pos`` (scene units): the one whose plate is
        there (nearest centre first), else the one whose line is nearest."""
        best_label: tuple[float, RelationItem] | None = None
        best_line: tuple[float, RelationItem] | None = None
        for arrow in self.pending_items.values():
            if not arrow.isVisible() or not arrow.boundingRect().contains(pos):
                continue
            label = arrow.label_rect()
            if label.contains(pos) and self.arrow_layer.writes_plate(arrow):
                c = label.center()
                d = math.hypot(c.x() - pos.x(), c.y() - pos.y())
                if best_label is None or d < best_label[0]:
                    best_label = (d, arrow)
            else:
                d_line = _near_line(arrow, pos)
                if d_line is not None and (best_line is None or d_line <= best_line[0]):
                    best_line = (d_line, arrow)  # ties: the later one, drawn on top
        if best_label is not None:
            return best_label[1]
        return best_line[1] if best_line is not None else None

    def hover_pending(self, pos: QPointF | None) -> None:
        """The pointer moved to ``pos`` (None: it left the canvas): the pending arrow under
        it shows its plate (on a dense frame, where pending plates are thinned out)."""
        now = self.pending_at(pos) if pos is not None and self.pending_items else None
        was = self._hovered_pending
        if now is was:
            return
        self._hovered_pending = now
        if was is not None and was.pending and was.hovered:
            was._set_hovered(False)
        if now is not None:
            now._set_hovered(True)

    def pending_text(self, arrow: RelationItem) -> str:
        s, o = arrow.pair
        ann = self.doc.ann
        predicate = self.suggestions.predicate(s, o) or "?"
        if ann is None or s not in ann.boxes or o not in ann.boxes:
            return f"Suggested: {predicate}"
        return (f"Suggested: {ann.boxes[s].label} #{s} {predicate} {ann.boxes[o].label} #{o}"
                " — click to accept, Shift+click or double-click to change")

    def pending_help(self, event: QGraphicsSceneHelpEvent) -> bool:
        """A tooltip request: True (and shown) if it was over a pending arrow."""
        arrow = self.pending_at(event.scenePos())
        if arrow is None:
            return False
        QToolTip.showText(event.screenPos(), self.pending_text(arrow), event.widget())
        event.accept()
        return True
