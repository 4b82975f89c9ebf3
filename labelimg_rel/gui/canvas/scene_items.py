"""The canvas scene's items: the document's boxes and relations as canvas items, kept in step.

A mixin of AnnotationScene (it uses the scene's dicts, indices and layout timer). A new image
re-points the items already on the canvas at its boxes and relations (surplus ones are hidden
and kept for the next image) instead of making, adding and removing every item on each D
(about 1 ms of a 13 ms step on 4 boxes and 12 arrows, measured A/B in one process). An edit
arrives as one Change per command step, and only the items it names are made, changed or
removed, and only the arrows between the boxes it touched are laid out again (each pair once).
An accepted suggestion's dashed arrow becomes the relation's arrow, and a removed relation's
arrow is kept for the undo or redo that brings it back.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

from PyQt5.QtCore import QRectF, pyqtBoundSignal
from PyQt5.QtGui import QColor
from PyQt5.QtWidgets import QGraphicsItem

from ...model import ImageAnnotation
from ...view_state import BoxVisibility, Pair, Suggestions
from ..document import AnnotationDocument, Change
from .arrow_layer import ArrowLayer
from .arrows import RelationItem
from .items import Z_ARROW, BoxItem, label_colour

RETIRED_MAX = 4000  # removed relations' arrows kept for an undo or redo (over G's 3,600)
SPARE_MAX = 500  # hidden items kept for the next image, of each kind (a frame rarely has more)


class SceneItems:
    """Boxes, arrows and pending arrows of AnnotationScene, following the document."""

    # Set by AnnotationScene, which this mixin serves (declared so both type-check).
    doc: AnnotationDocument
    suggestions: Suggestions
    visibility: BoxVisibility
    known_labels: list[str]
    arrow_layer: ArrowLayer
    boxes: dict[int, BoxItem]
    arrows: dict[int, RelationItem]
    pending_items: dict[Pair, RelationItem]
    picks: list[int]
    focus_box: int | None
    view_scale: float
    _retired: dict[int, RelationItem]
    _spare_boxes: list[BoxItem]
    _spare_arrows: list[RelationItem]
    _selected_arrows: set[RelationItem]
    _by_pair: dict[frozenset[int], set[int]]
    _by_box: dict[int, set[frozenset[int]]]
    _hover_box: int | None
    _pending_serial: int
    _gap: float
    _head: float

    if TYPE_CHECKING:  # AnnotationScene's (and CanvasFocus's) signals and methods
        picks_changed: pyqtBoundSignal

        def addItem(self, item: QGraphicsItem | None) -> None: ...  # noqa: N802 - Qt's
        def removeItem(self, item: QGraphicsItem | None) -> None: ...  # noqa: N802 - Qt's
        def clearSelection(self) -> None: ...  # noqa: N802 - Qt's
        def mouseGrabberItem(self) -> QGraphicsItem | None: ...  # noqa: N802 - Qt's
        def selectedItems(self) -> list[QGraphicsItem]: ...  # noqa: N802 - Qt's
        def image_rect(self) -> QRectF: ...
        def schedule_layout(self) -> None: ...
        def _update_focus(self, force: bool = False) -> None: ...
        def _style_arrow(self, arrow: RelationItem) -> None: ...
        def _apply_visibility(self, item: RelationItem) -> None: ...
        def _box_hovered(self, box_id: int, entered: bool) -> None: ...
        def _box_edited(self, box_id: int, rect: tuple[int, int, int, int],
                        text: str) -> None: ...

    def _ann(self) -> ImageAnnotation:
        ann = self.doc.ann
        assert ann is not None  # the document signals changes of a loaded image only
        return ann

    def rebuild(self) -> None:
        """Show the document's image anew: the items on the canvas become spares, re-pointed
        at the new boxes and relations as they are made (_on_box_changed, _ensure_arrow).
        Pending arrows were never added to the scene (pending_hits.py): dropped."""
        if self.selectedItems():
            self.clearSelection()  # one selectionChanged, as removing them gave
        self.pending_items.clear()  # the controller clears the suggestions themselves
        self._retired.clear()
        self._selected_arrows = set()
        self._spare_boxes = self._spares(self._spare_boxes, self.boxes.values())
        self._spare_arrows = self._spares(self._spare_arrows, self.arrows.values())
        self.boxes.clear()
        self.arrows.clear()
        self._by_pair.clear()
        self._by_box.clear()
        self.picks.clear()
        self._hover_box = self.focus_box = None
        self.schedule_layout()
        ann = self.doc.ann
        if ann is not None:
            diag = (ann.width ** 2 + ann.height ** 2) ** 0.5
            self._gap, self._head = max(6.0, diag * 0.01), max(8.0, diag * 0.012)
            for bid in ann.boxes:
                self._on_box_changed(bid, update_arrows=False)
            cached = len(self.boxes) >= BoxItem.CACHE_MIN_BOXES
            for box in self.boxes.values():
                box.set_cached(cached)
            for rid in ann.relations:
                self._ensure_arrow(rid)
        for spare in [*self._spare_boxes, *self._spare_arrows]:
            if spare.isVisible():
                spare.setVisible(False)  # the surplus of a smaller frame
        if ann is not None:
            self._relayout_all()
        self.picks_changed.emit()

    def _spares(self, spares: list, shown: Iterable[QGraphicsItem]) -> list:
        """The items of the image being left, kept for the next (the last ones made are used
        first), but not one under the mouse or grabbing it: Qt keeps hover and grab state per
        item, and a re-pointed box would inherit the old one's."""
        grabber = self.mouseGrabberItem()
        for item in shown:
            if getattr(item, "hovered", False) or item is grabber:
                self.removeItem(item)
            else:
                spares.append(item)
        while len(spares) > SPARE_MAX:
            self.removeItem(spares.pop(0))
        return spares

    def _spare_box(self, box_id: int, colour: QColor) -> BoxItem | None:
        """A spare box item re-pointed at ``box_id`` (its rect and text are set next)."""
        if not self._spare_boxes:
            return None
        item = self._spare_boxes.pop()
        item.box_id, item.role = box_id, ""
        item.short = item.label_hidden = False  # until the layout places its label
        item.cancel_edit()
        item.set_colour(colour)
        return item

    def _spare_arrow(self, relation_id: int) -> RelationItem | None:
        """A spare arrow re-pointed at ``relation_id`` (its text and geometry are set next)."""
        if not self._spare_arrows:
            return None
        item = self._spare_arrows.pop()
        item.relation_id, item.pending, item.lane, item.role = relation_id, False, 0, ""
        item.set_in_issue(False)  # the review of the new image marks its own
        item.clear_placement()
        if not item.isVisible():
            item.setVisible(True)
        return item

    # ---- document -> items ----------------------------------------------------------------
    def _on_box_changed(self, box_id: int, update_arrows: bool = True) -> None:
        box = self._ann().boxes[box_id]
        item = self.boxes.get(box_id)
        colour = label_colour(box.label, self.known_labels)
        if item is None:
            item = self._spare_box(box_id, colour)
            if item is None:
                item = BoxItem(box_id, colour)
                item.on_moved = self._relayout_box
                item.on_edited = self._box_edited
                item.on_hover = self._box_hovered
                self.addItem(item)
            item.bounds = self.image_rect()
            item.set_view_scale(self.view_scale)
            visible = self.visibility.is_visible(box_id)
            if item.isVisible() != visible:
                item.setVisible(visible)
            self.boxes[box_id] = item
        else:
            item.set_colour(colour)
        item.set_model_rect(box.rect)
        item.set_text(box.label)
        self.schedule_layout()
        if update_arrows:
            self._relayout_box(box_id)

    def _on_box_removed(self, box_id: int) -> None:
        item = self.boxes.pop(box_id, None)
        if item is not None:
            self.removeItem(item)
            self.schedule_layout()
        if self._hover_box == box_id:
            self._hover_box = None
        if self.focus_box == box_id:
            self._update_focus()
        if box_id in self.picks:
            self.picks.remove(box_id)
            self.picks_changed.emit()

    def _ensure_arrow(self, relation_id: int) -> RelationItem:
        item = self.arrows.get(relation_id)
        rel = self._ann().relations[relation_id]
        if item is None:
            # An accepted suggestion: its dashed arrow, already placed, becomes the relation's
            # (and joins the scene: pending arrows are the layer's alone, pending_hits.py);
            # a relation back from an undo (or a redo) gets its old arrow back.
            item = self.pending_items.pop((rel.subject_id, rel.object_id), None)
            if item is not None:
                item.relation_id, item.pending = relation_id, False
                if item.hovered:
                    item.hovered = False
                    item.setZValue(Z_ARROW)
                item.set_text(rel.predicate, bool(rel.flag))  # resized before Qt indexes it
                self.addItem(item)
            elif relation_id in self._retired:
                item = self._retired.pop(relation_id)
                self.addItem(item)
            else:
                item = self._spare_arrow(relation_id)
                if item is None:
                    item = RelationItem(relation_id, self.arrow_layer)
                    self.addItem(item)
                item.gap, item.head = self._gap, self._head
            self.arrows[relation_id] = item
        self.schedule_layout()
        self._unindex(item)
        item.pair = (rel.subject_id, rel.object_id)
        key = frozenset(item.pair)
        self._by_pair.setdefault(key, set()).add(relation_id)
        for bid in item.pair:
            self._by_box.setdefault(bid, set()).add(key)
        item.set_text(rel.predicate, bool(rel.flag))
        self._style_arrow(item)
        if rel.flag or item.toolTip():
            item.setToolTip(rel.flag or "")
        return item

    def on_change(self, change: Change) -> None:
        """One command's effect: only the items it names are made, changed or removed, and
        only the arrows between the boxes it touched are laid out again, each pair once."""
        pairs: set[tuple[int, int]] = set()

        def touch(pair: tuple[int, int]) -> None:
            pairs.add((min(pair), max(pair)))

        for rid in change.relations_removed:
            item = self.arrows.pop(rid, None)
            if item is not None:
                self._unindex(item)
                self._retire(item)
                touch(item.pair)
        for bid in change.boxes_removed:
            self._on_box_removed(bid)
        for bid in change.boxes:
            self._on_box_changed(bid, update_arrows=False)
            for key in self._by_box.get(bid, ()):
                a, b = key
                touch((a, b))
        for rid in change.relations:
            old = self.arrows.get(rid)
            if old is not None:
                touch(old.pair)
            touch(self._ensure_arrow(rid).pair)
        for a, b in pairs:
            self._relayout_pair(a, b)
        if change.relations_removed or change.relations:
            self.arrow_layer.invalidate()

    def _arrow_selection_changed(self) -> None:
        """Tell the arrows whose selection changed (RelationItem.selection_changed)."""
        now = {i for i in self.selectedItems() if isinstance(i, RelationItem)}
        for item in now ^ self._selected_arrows:
            item.selection_changed()
        self._selected_arrows = now

    def _retire(self, item: RelationItem) -> None:
        """Take a removed relation's arrow off the canvas, kept (the last RETIRED_MAX) for the
        undo or redo that brings the relation back: made and laid out again, 870 arrows took
        most of a redo."""
        if item.isSelected():
            item.setSelected(False)
        if item.hovered:
            item.hovered = False
            item.setZValue(Z_ARROW)
        self.removeItem(item)
        self._retired[item.relation_id] = item
        while len(self._retired) > RETIRED_MAX:
            del self._retired[next(iter(self._retired))]

    def _unindex(self, item: RelationItem) -> None:
        key = frozenset(item.pair)
        ids = self._by_pair.get(key)
        if ids is None or item.relation_id not in ids:
            return
        ids.discard(item.relation_id)
        if not ids:
            del self._by_pair[key]
            for bid in item.pair:
                self._by_box.get(bid, set()).discard(key)

    # ---- arrow layout ---------------------------------------------------------------------
    def _relayout_all(self) -> None:
        for pair in list(self._by_pair):
            self._relayout_pair(*pair)

    def _relayout_box(self, box_id: int) -> None:
        for pair in list(self._by_box.get(box_id, ())):
            self._relayout_pair(*pair)

    def _relayout_pair(self, a: int, b: int) -> None:
        """Lanes and geometry of every arrow between boxes ``a`` and ``b`` (both ways), the
        pending ones included; each box's rect is read once."""
        ann = self._ann()
        ia, ib = self.boxes.get(a), self.boxes.get(b)
        rects = {} if ia is None or ib is None else \
            {a: ia.scene_rect_now(), b: ib.scene_rect_now()}
        lanes: dict[tuple[int, int], int] = {}
        for rid in sorted(self._by_pair.get(frozenset((a, b)), ())):
            rel = ann.relations.get(rid)
            item = self.arrows.get(rid)
            if rel is None or item is None or rel.subject_id not in rects \
                    or rel.object_id not in rects:
                continue
            d = (rel.subject_id, rel.object_id)
            item.lane = lanes.get(d, 0)
            lanes[d] = item.lane + 1
            item.update_geometry(rects[d[0]], rects[d[1]])
            self._apply_visibility(item)
        self.schedule_layout()
        if not rects:
            return
        for d in ((a, b), (b, a)):
            item = self.pending_items.get(d)
            if item is not None:
                item.lane = lanes.get(d, 0)
                item.update_geometry(rects[d[0]], rects[d[1]])

    def mark_issues(self, relation_ids: set[int]) -> None:
        for rid, item in self.arrows.items():
            item.set_in_issue(rid in relation_ids)

    def _visibility_changed(self, box_id: int | None, visible: bool) -> None:
        targets = list(self.boxes) if box_id is None else [box_id]
        for bid in targets:
            item = self.boxes.get(bid)
            if item is not None and item.isVisible() != self.visibility.is_visible(bid):
                item.setVisible(self.visibility.is_visible(bid))
                self._relayout_box(bid)

    # ---- pending suggestions --------------------------------------------------------------
    def _suggestions_changed(self, added: list[Pair], removed: list[Pair]) -> None:
        for pair in removed:
            self.pending_items.pop(pair, None)
        for s, o in added:
            predicate = self.suggestions.predicate(s, o)
            if predicate is None or s not in self.boxes or o not in self.boxes:
                continue
            self._pending_serial += 1  # negative ids: never a relation's
            item = RelationItem(-self._pending_serial, self.arrow_layer)
            item.gap, item.head = self._gap, self._head
            item.pending = True
            item.pair = (s, o)
            item.set_text(predicate + " ?", False)
            item.tag.colour = QColor(0, 130, 50, 220)
            self._style_arrow(item)
            self.pending_items[(s, o)] = item  # not added to the scene: the layer draws it
        for s, o in {frozenset(p) for p in added}:
            self._relayout_pair(s, o)
        self.schedule_layout()
        self.arrow_layer.invalidate()
