"""The canvas scene's layout and focus duties, kept apart from its gesture handling.

A mixin of AnnotationScene (it uses the scene's boxes, arrows and timer): the box labels and
predicate plates are laid out again, coalesced, whenever something they depend on changed, and
the focused box (the one selected, else the one under the mouse) restyles the arrows.
"""

from __future__ import annotations

from PyQt5.QtCore import QCoreApplication, QEvent, Qt

from .arrows import RelationItem
from .canvas_layout import LayoutReport, layout_canvas

LAYOUT_EVENT = QEvent.Type(QEvent.registerEventType())


class CanvasFocus:
    """Layout scheduling and box focus for AnnotationScene."""

    # ---- label and plate layout -----------------------------------------------------------
    def schedule_layout(self) -> None:
        """Mark the layout stale; it is redone once, before the next paint.

        A posted event of high priority, not a zero timer: it goes ahead of the scene's own
        queued processing of the items that changed (which paints the view), so the frame
        shows the new layout. A zero timer ran after that paint, whose plates then moved: two
        full paints per image switch, the second only to show the layout."""
        self._layout_dirty = True
        self.arrow_layer.invalidate()
        if not self._layout_posted:
            self._layout_posted = True
            QCoreApplication.postEvent(self, QEvent(LAYOUT_EVENT), Qt.HighEventPriority)

    def event(self, event: QEvent) -> bool:
        if event.type() == LAYOUT_EVENT:
            self._layout_posted = False
            if self._layout_dirty:
                self.ensure_layout()
                # The items it moved: the scene processes them now, not after the frame it
                # already has on its way (that would be a second paint of the same pixels).
                QCoreApplication.sendPostedEvents(self, QEvent.MetaCall)
            return True
        return super().event(event)  # type: ignore[misc]  # QGraphicsScene's, via the MRO

    def ensure_layout(self) -> LayoutReport:
        """The current layout (computed now if stale): placed rects and hidden counts."""
        if self._layout_dirty:
            self._layout_dirty = False
            self.layout_report = layout_canvas(self, self._plate_state)
            self.arrow_layer.invalidate()
            self.layout_changed.emit(self.layout_report)
        return self.layout_report

    # ---- focus ----------------------------------------------------------------------------
    def _box_hovered(self, box_id: int, entered: bool) -> None:
        if entered:
            self._hover_box = box_id
        elif self._hover_box == box_id:
            self._hover_box = None
        self._update_focus()

    def clear_focus(self) -> None:
        """Focus no box: unselect the boxes and forget the hovered one until the mouse enters
        a box again. After G the user reads every suggestion; the box drawn last (still
        selected, the mouse still on it) would dim all but its own."""
        self._hover_box = None
        if self.selected_box_ids():
            self.select_only(relation_ids=self.selected_relation_ids())
        self._update_focus()

    def set_focus_only(self, on: bool) -> None:
        """Show only the focused box's arrows (all arrows while no box is focused)."""
        self.focus_only = on
        self._update_focus(force=True)

    def _update_focus(self, force: bool = False) -> None:
        boxes = self.selected_box_ids()
        focus = boxes[0] if len(boxes) == 1 else self._hover_box
        if focus is not None and focus not in self.boxes:
            focus = None
        if focus == self.focus_box and not force:
            return
        self.focus_box = focus
        for arrow in self._all_arrows():
            self._style_arrow(arrow)
        if self.focus_only or force:
            for arrow in self.arrows.values():
                self._apply_visibility(arrow)
            self.schedule_layout()
        self.arrow_layer.invalidate()
        self.focus_changed.emit(focus)

    def _style_arrow(self, arrow: RelationItem) -> None:
        f = self.focus_box
        arrow.role = "" if f is None else "out" if arrow.pair[0] == f else \
            "in" if arrow.pair[1] == f else "dim"
        if arrow.pending:
            arrow.setVisible(not (self.focus_only and arrow.role == "dim"))

    def _apply_visibility(self, item: RelationItem) -> None:
        sa, sb = self.boxes.get(item.pair[0]), self.boxes.get(item.pair[1])
        visible = sa is not None and sb is not None and sa.isVisible() and sb.isVisible()
        item.setVisible(visible and not (self.focus_only and item.role == "dim"))
