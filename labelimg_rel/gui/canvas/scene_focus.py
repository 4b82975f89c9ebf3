"""The canvas scene's layout and focus duties, kept apart from its gesture handling.

A mixin of AnnotationScene (it uses the scene's boxes and arrows): the box labels and
predicate plates are laid out again, coalesced, whenever something they depend on changed, and
the focused box (the one selected, else the one under the mouse) restyles the arrows.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, cast

from PyQt5.QtCore import QCoreApplication, QEvent, QObject, Qt, pyqtBoundSignal

from .arrow_layer import ArrowLayer
from .arrows import RelationItem
from .canvas_layout import LayoutReport
from .items import BoxItem

LAYOUT_EVENT = QEvent.Type(QEvent.registerEventType())


class CanvasFocus:
    """Layout scheduling and box focus for AnnotationScene."""

    # Set by AnnotationScene, which this mixin serves (declared so both type-check).
    arrow_layer: ArrowLayer
    boxes: dict[int, BoxItem]
    arrows: dict[int, RelationItem]
    layout_report: LayoutReport
    focus_box: int | None
    focus_only: bool
    _hover_box: int | None
    _layout_dirty: bool
    _layout_posted: bool

    if TYPE_CHECKING:  # AnnotationScene's signals and methods
        layout_changed: pyqtBoundSignal
        focus_changed: pyqtBoundSignal

        def _layout_now(self) -> LayoutReport: ...
        def _all_arrows(self) -> list[RelationItem]: ...
        def selected_box_ids(self) -> list[int]: ...
        def selected_relation_ids(self) -> list[int]: ...
        def select_only(self, box_ids: Iterable[int] = (),
                        relation_ids: Iterable[int] = ()) -> None: ...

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
            QCoreApplication.postEvent(cast(QObject, self), QEvent(LAYOUT_EVENT),
                                       Qt.EventPriority.HighEventPriority)

    def _layout_event(self, event: QEvent) -> bool:
        """The scene's event(): True if ``event`` was the layout's (and it ran)."""
        if event.type() != LAYOUT_EVENT:
            return False
        self._layout_posted = False
        if self._layout_dirty:
            self.ensure_layout()
            # The items it moved: the scene processes them now, not after the frame it
            # already has on its way (that would be a second paint of the same pixels).
            QCoreApplication.sendPostedEvents(cast(QObject, self), QEvent.Type.MetaCall)
        return True

    def ensure_layout(self) -> LayoutReport:
        """The current layout (computed now if stale): placed rects and hidden counts."""
        if self._layout_dirty:
            self._layout_dirty = False
            self.layout_report = self._layout_now()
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
            visible = not (self.focus_only and arrow.role == "dim")
            if arrow.isVisible() != visible:
                arrow.setVisible(visible)

    def _apply_visibility(self, item: RelationItem) -> None:
        sa, sb = self.boxes.get(item.pair[0]), self.boxes.get(item.pair[1])
        visible = sa is not None and sb is not None and sa.isVisible() and sb.isVisible()
        item.setVisible(visible and not (self.focus_only and item.role == "dim"))
