"""Apply the plate layout to the canvas: box labels first, then the arrows' predicate plates.

The geometry is plate_layout.py's (pure, tested on its own); this module only gathers the
visible boxes and arrows of a scene, converts their screen-pixel plate sizes to scene units at
the current zoom, and writes the result back onto the items. The report it returns is what the
tests (and the status bar) read: the placed rectangles and how many plates had no room.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

from PyQt5.QtCore import QRectF

from .arrows import LABEL_LIMIT, RelationItem
from .items import BoxItem, Plate
from .plate_layout import Rect
from .plate_state import PlateState


class LaidOutScene(Protocol):
    """What the layout reads of the scene (the scene calls the layout: no import back)."""

    view_scale: float
    boxes: dict[int, BoxItem]

    def image_rect(self) -> QRectF: ...

    def selected_box_ids(self) -> list[int]: ...

    def all_arrows(self) -> list[RelationItem]: ...

GAP_PX = 2.0  # free space kept between two plates, in screen pixels


@dataclass
class LayoutReport:
    """Scene-unit rectangles of everything written on the canvas, and what did not fit."""

    label_rects: dict[int, QRectF] = field(default_factory=dict)  # box id -> label
    plate_rects: dict[int, QRectF] = field(default_factory=dict)  # relation id -> plate
    pending_rects: dict[tuple[int, int], QRectF] = field(default_factory=dict)
    hidden_plates: int = 0  # arrows whose plate shows only on hover or selection
    hidden_labels: int = 0
    short_labels: int = 0
    dense: bool = False  # too many arrows: plates only for selected / hovered ones
    placed_labels: int = 0  # how many this run placed (0: a remembered state; an edit: few)
    placed_plates: int = 0

    def all_rects(self) -> list[QRectF]:
        return [*self.label_rects.values(), *self.plate_rects.values(),
                *self.pending_rects.values()]

    def summary(self) -> str:
        shown = len(self.plate_rects) + len(self.pending_rects)
        text = f"{shown} plate(s) shown"
        if self.hidden_plates:
            text += f", {self.hidden_plates} hidden (hover an arrow to read it)"
        return text


def _rect(r: QRectF) -> Rect:
    return (r.left(), r.top(), r.right(), r.bottom())


def plate_key(arrow: RelationItem) -> tuple[int, int, int]:
    """A plate's name in the layout: its arrow's (subject, object, lane), which an accepted
    suggestion keeps, so its plate stays where it was (by relation id, G then Enter placed
    every plate twice)."""
    return (*arrow.pair, arrow.lane)


def layout_canvas(scene: LaidOutScene, state: PlateState | None = None) -> LayoutReport:
    """Place every visible label and plate of ``scene`` at its current zoom. With ``state``
    (the scene keeps one), a remembered state is reused and an edit places only what changed
    (plate_state.py); without, everything is placed anew."""
    state = state if state is not None else PlateState()
    report = LayoutReport()
    s = scene.view_scale if scene.view_scale > 0 else 1.0
    pad = GAP_PX / s
    image = scene.image_rect()
    bounds = _rect(image) if not image.isEmpty() else None
    selected = set(scene.selected_box_ids())
    boxes = sorted((b for b in scene.boxes.values() if b.isVisible()),
                   key=lambda b: (b.box_id not in selected, b.box_id))
    label_inputs = []
    for b in boxes:
        w, h = Plate.measure(b.full_text)
        sw, sh = Plate.measure(b.short_text())
        label_inputs.append((b.box_id, (_rect(b.scene_rect_now()), (w / s, h / s),
                                        (sw / s, sh / s))))
    arrows = [a for a in scene.all_arrows() if a.isVisible()]
    report.dense = len(arrows) > LABEL_LIMIT

    def priority(a: RelationItem) -> tuple:
        # Selected, then flagged, then focused arrows first; short arrows (fewest spots) next.
        return (not a.isSelected(), not (a.flagged or a.in_issue), a.role not in ("out", "in"),
                a.line().length(), plate_key(a))

    if report.dense:
        arrows = []
    arrows.sort(key=priority)
    plate_inputs = [(plate_key(a), ((a.line().x1(), a.line().y1(), a.line().x2(),
                                     a.line().y2()),
                                    (a.tag.rect.width() / s, a.tag.rect.height() / s)))
                    for a in arrows]
    placed = state.layout(label_inputs, plate_inputs, bounds, pad)
    report.placed_labels, report.placed_plates = placed.placed_labels, placed.placed_plates
    for box in boxes:
        rect, short = placed.labels[box.box_id]
        box.place_label(rect, short)
        if rect is None:
            report.hidden_labels += 1
        else:
            report.label_rects[box.box_id] = QRectF(rect[0], rect[1], rect[2] - rect[0],
                                                    rect[3] - rect[1])
            report.short_labels += short
    if report.dense:
        for arrow in scene.all_arrows():
            arrow.clear_placement()
        return report
    for arrow in arrows:
        rect = placed.plates[plate_key(arrow)]
        q = None if rect is None else QRectF(rect[0], rect[1], rect[2] - rect[0],
                                             rect[3] - rect[1])
        arrow.set_placement(q)
        if q is None:
            report.hidden_plates += 1
        elif arrow.pending:
            report.pending_rects[arrow.pair] = q
        else:
            report.plate_rects[arrow.relation_id] = q
    for arrow in scene.all_arrows():
        if not arrow.isVisible():
            arrow.clear_placement()
    return report
