"""The plate layout kept between runs: remembered per annotation state, redone only where the
inputs changed. Pure geometry, no Qt (plate_layout.py places; this decides what to place).

A full layout of a frame is greedy and order-dependent (plate_layout.py), so it costs every
plate's candidates on every run. Two things make most runs cheaper:

- **Remembered states.** The result is kept for the last CACHE_STATES input sets (box rects,
  label and plate sizes, arrow segments, order, zoom): stepping back to an image, or undoing
  back to a state, takes its layout as it was, without placing anything.
- **Edits.** When the bounds and zoom are the same and only some boxes or arrows changed, only
  those are placed again: the labels of changed boxes (among the other labels, as in a full
  layout), then the plates of changed arrows, plates a moved label now covers, and plates that
  had no room (a removal may have made some), in the order given. Every other plate keeps its
  spot, so a reviewer's eye finds it where it was; so does a plate whose arrow stayed and whose
  text got shorter (an accepted suggestion loses its " ?"), centred where it was. No two rects
  overlap either way.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass, field

from .plate_layout import (
    Rect,
    RectIndex,
    Segment,
    _grown,
    inside,
    label_candidates,
    overlaps,
    place_labels,
    place_plate,
    place_plates,
)

CACHE_STATES = 64
_MISSING = object()
Key = Hashable
LabelInput = tuple[Rect, tuple[float, float], tuple[float, float]]  # box, size, short size
PlateInput = tuple[Segment, tuple[float, float]]  # arrow, plate size


@dataclass
class Placement:
    """Where each label (box key -> rect, short) and plate (arrow key -> rect) went; None:
    no room. ``placed``: how many labels and plates this run actually placed (0 when the
    state was remembered): what tests count."""

    labels: dict[Key, tuple[Rect | None, bool]] = field(default_factory=dict)
    plates: dict[Key, Rect | None] = field(default_factory=dict)
    placed_labels: int = 0
    placed_plates: int = 0


class _Grid:
    """A uniform grid of keyed rectangles with removal (plate_layout.RectIndex has none)."""

    def __init__(self, cell: float) -> None:
        self.cell = max(cell, 1e-6)
        self._cells: dict[tuple[int, int], dict[Key, Rect]] = {}

    def _keys(self, r: Rect) -> list[tuple[int, int]]:
        c = self.cell
        return [(i, j) for i in range(int(r[0] // c), int(r[2] // c) + 1)
                for j in range(int(r[1] // c), int(r[3] // c) + 1)]

    def add(self, key: Key, r: Rect) -> None:
        for k in self._keys(r):
            self._cells.setdefault(k, {})[key] = r

    def remove(self, key: Key, r: Rect) -> None:
        for k in self._keys(r):
            cell = self._cells.get(k)
            if cell is not None:
                cell.pop(key, None)

    def hits(self, r: Rect) -> bool:
        """overlaps() written out, as in plate_layout.RectIndex.hits (the hot loop of an edit's
        layout: G on 10 boxes asks it about 2,700 times)."""
        c, cells = self.cell, self._cells
        x1, y1, x2, y2 = r
        j1, j2 = int(y1 // c), int(y2 // c) + 1
        for i in range(int(x1 // c), int(x2 // c) + 1):
            for j in range(j1, j2):
                cell = cells.get((i, j))
                if cell:
                    for o in cell.values():
                        if x1 < o[2] and o[0] < x2 and y1 < o[3] and o[1] < y2:
                            return True
        return False

    def hit_keys(self, r: Rect) -> set[Key]:
        return {key for k in self._keys(r) for key, other in self._cells.get(k, {}).items()
                if overlaps(r, other)}


def _shrunk(rect: Rect, size: tuple[float, float]) -> Rect:
    """``size`` centred where ``rect`` was (within it, so clear of whatever it was clear of)."""
    cx, cy, w, h = (rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2, size[0], size[1]
    return (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)


class PlateState:
    """One canvas's layout across runs (see the module docstring)."""

    def __init__(self) -> None:
        self._remembered: OrderedDict[Hashable, Placement] = OrderedDict()
        self._frame: tuple[Rect | None, float] | None = None  # bounds and pad of the last run
        self._labels_in: dict[Key, LabelInput] = {}
        self._plates_in: dict[Key, PlateInput] = {}
        self._out = Placement()

    def layout(self, labels: Sequence[tuple[Key, LabelInput]],
               plates: Sequence[tuple[Key, PlateInput]], bounds: Rect | None,
               pad: float) -> Placement:
        """Labels then plates, each list in priority order; see the module docstring."""
        state = (bounds, pad, tuple(labels), tuple(plates))
        known = self._remembered.get(state)
        if known is not None:
            self._remembered.move_to_end(state)
            out = Placement(dict(known.labels), dict(known.plates))
        elif self._frame == (bounds, pad) and self._same_order(labels, self._labels_in) \
                and self._same_order(plates, self._plates_in):
            out = self._update(labels, plates, bounds, pad)
        else:
            out = self._full(labels, plates, bounds, pad)
        self._frame = (bounds, pad)
        self._labels_in, self._plates_in = dict(labels), dict(plates)
        self._out = out
        if known is None:
            self._remembered[state] = Placement(dict(out.labels), dict(out.plates))
            while len(self._remembered) > CACHE_STATES:
                self._remembered.popitem(last=False)
        return out

    @staticmethod
    def _same_order(given: Sequence[tuple[Key, object]], before: Mapping[Key, object]) -> bool:
        """The unchanged entries come in the order they came last time (the previous dict's
        order). Else the priorities moved (a selection, a focused box): a full layout, as
        the order decides who gets the good spots."""
        same = [key for key, value in given if before.get(key, _MISSING) == value]
        kept = set(same)
        return same == [key for key in before if key in kept]

    @staticmethod
    def _full(labels: Sequence[tuple[Key, LabelInput]],
              plates: Sequence[tuple[Key, PlateInput]], bounds: Rect | None,
              pad: float) -> Placement:
        got = place_labels([b for _, (b, _s, _ss) in labels], [s for _, (_b, s, _ss) in labels],
                           [ss for _, (_b, _s, ss) in labels], bounds, pad)
        out = Placement(placed_labels=len(labels), placed_plates=len(plates))
        for (key, _), rect, short in zip(labels, got.rects, got.short, strict=True):
            out.labels[key] = (rect, short)
        # No plate, no placing: with no plate sizes the grid's cells would be 2 scene units,
        # and each box label alone filled hundreds of them.
        placed = place_plates([seg for _, (seg, _s) in plates], [s for _, (_seg, s) in plates],
                              [r for r in got.rects if r is not None], bounds, pad) \
            if plates else []
        for (key, _), rect in zip(plates, placed, strict=True):
            out.plates[key] = rect
        return out

    def _update(self, labels: Sequence[tuple[Key, LabelInput]],
                plates: Sequence[tuple[Key, PlateInput]], bounds: Rect | None,
                pad: float) -> Placement:
        old = self._out
        sizes = [s for _, (_b, s, _ss) in labels] + [s for _, (_seg, s) in plates]
        cell = max((max(s) for s in sizes), default=1.0) * 2
        label_grid, plate_grid = _Grid(cell), _Grid(cell)
        out = Placement()
        moved_labels = []
        for key, given in labels:
            kept = old.labels.get(key)
            if kept is not None and self._labels_in.get(key) == given:
                out.labels[key] = kept
                if kept[0] is not None:
                    label_grid.add(key, kept[0])
            else:
                moved_labels.append((key, given))
        for key, (box, size, short_size) in moved_labels:  # among the other labels, in order
            out.labels[key] = self._place_label(key, box, size, short_size, label_grid, bounds,
                                                pad)
            out.placed_labels += 1
        changed_labels = {key for key, _ in moved_labels}
        kept_plates = {}
        for key, plate in plates:
            rect = old.plates.get(key)
            if rect is None:
                continue
            before = self._plates_in.get(key)
            if before == plate:
                kept_plates[key] = rect
            elif before is not None and before[0] == plate[0] and plate[1][0] <= before[1][0] \
                    and plate[1][1] <= before[1][1]:
                rect = _shrunk(rect, plate[1])  # same arrow, shorter text: it still fits there
                kept_plates[key] = rect
            else:
                continue
            plate_grid.add(key, rect)
        for key in changed_labels:  # a label's new spot wins over the plates kept there
            rect = out.labels[key][0]
            if rect is not None:
                for hit in plate_grid.hit_keys(_grown(rect, pad)):
                    plate_grid.remove(hit, kept_plates.pop(hit))
        # What a plate placed now must not cover, in one index (two took twice the lookups
        # of every candidate: G on 10 boxes tries about 2,700).
        taken = RectIndex(cell)
        for rect, _short in out.labels.values():
            if rect is not None:
                taken.add(rect)
        for rect in kept_plates.values():
            taken.add(rect)
        for key, (seg, (w, h)) in plates:
            if key in kept_plates:
                out.plates[key] = kept_plates[key]
                continue
            out.plates[key] = place_plate(seg, w, h, bounds, taken, pad)
            out.placed_plates += 1
        return out

    @staticmethod
    def _place_label(key: Key, box: Rect, size: tuple[float, float],
                     short_size: tuple[float, float], grid: _Grid, bounds: Rect | None,
                     pad: float) -> tuple[Rect | None, bool]:
        """place_labels' rule for one label: its first free corner, else shortened, else
        hidden."""
        for (w, h), short in ((size, False), (short_size, True)):
            for cand in label_candidates(box, w, h):
                if inside(cand, bounds) and not grid.hits(_grown(cand, pad)):
                    grid.add(key, cand)
                    return cand, short
        return None, False
