"""Where predicate plates and box labels go so that none overlaps another: pure geometry, no Qt.

A reviewer reads a dense scene graph plate by plate, so a plate that covers another (or a box
label) is worse than one that is not shown: each plate slides along its own arrow (nearer the
subject end first), then steps aside perpendicular to it (its own lane side first), and one that
still finds no free spot is left out and counted; the canvas shows it on hover. Rectangles are
(x1, y1, x2, y2) in scene units; sizes come in scene units too (the canvas divides its fixed
screen-pixel sizes by the zoom), so the layout is redone on zoom changes only, never per paint.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

Rect = tuple[float, float, float, float]
Segment = tuple[float, float, float, float]  # x1, y1 (subject end), x2, y2 (object end)

T_STEPS = (0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65, 0.7)
SIDE_STEPS = 4  # how many plate-widths a plate may step aside from its arrow, each way


def overlaps(a: Rect, b: Rect) -> bool:
    """Strict overlap: rectangles that only touch do not overlap."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def inside(a: Rect, bounds: Rect | None) -> bool:
    return bounds is None or (a[0] >= bounds[0] and a[1] >= bounds[1]
                              and a[2] <= bounds[2] and a[3] <= bounds[3])


class RectIndex:
    """A uniform grid of placed rectangles: collision tests cost O(neighbours), not O(placed)."""

    def __init__(self, cell: float) -> None:
        self.cell = max(cell, 1e-6)
        self._cells: dict[tuple[int, int], list[Rect]] = {}

    def _keys(self, r: Rect) -> list[tuple[int, int]]:
        c = self.cell
        return [(i, j) for i in range(math.floor(r[0] / c), math.floor(r[2] / c) + 1)
                for j in range(math.floor(r[1] / c), math.floor(r[3] / c) + 1)]

    def add(self, r: Rect) -> None:
        for k in self._keys(r):
            self._cells.setdefault(k, []).append(r)

    def hits(self, r: Rect) -> bool:
        """overlaps() against the rects of the cells ``r`` touches, written out: a layout asks
        this thousands of times (every candidate of every plate), and the generator form took
        most of a dense frame's layout."""
        c, cells = self.cell, self._cells
        x1, y1, x2, y2 = r
        j1, j2 = math.floor(y1 / c), math.floor(y2 / c) + 1
        for i in range(math.floor(x1 / c), math.floor(x2 / c) + 1):
            for j in range(j1, j2):
                for o in cells.get((i, j), ()):
                    if x1 < o[2] and o[0] < x2 and y1 < o[3] and o[1] < y2:
                        return True
        return False


def _grown(r: Rect, pad: float) -> Rect:
    return (r[0] - pad, r[1] - pad, r[2] + pad, r[3] + pad)


@dataclass
class LabelPlacement:
    """Box labels: the rect each one got (None = hidden), and which were shortened."""

    rects: list[Rect | None] = field(default_factory=list)
    short: list[bool] = field(default_factory=list)


def label_candidates(box: Rect, w: float, h: float) -> list[Rect]:
    """Above the top-left corner (LabelImg's habit), then inside it, then the other corners."""
    x1, y1, x2, y2 = box
    return [(x1, y1 - h, x1 + w, y1), (x1, y1, x1 + w, y1 + h), (x1, y2, x1 + w, y2 + h),
            (x1, y2 - h, x1 + w, y2), (x2 - w, y1 - h, x2, y1), (x2 - w, y1, x2, y1 + h),
            (x2 - w, y2, x2, y2 + h), (x2 - w, y2 - h, x2, y2)]


def place_labels(boxes: Sequence[Rect], sizes: Sequence[tuple[float, float]],
                 short_sizes: Sequence[tuple[float, float]], bounds: Rect | None = None,
                 pad: float = 0.0) -> LabelPlacement:
    """Give every box label a corner spot clear of the others, in the order given (the caller
    puts selected boxes first); a label with no free spot is tried shortened, then hidden."""
    out = LabelPlacement()
    index = RectIndex(max((max(s) for s in sizes), default=1.0) * 2)
    for box, (w, h), (sw, sh) in zip(boxes, sizes, short_sizes, strict=True):
        chosen, short = None, False
        for size_w, size_h, is_short in ((w, h, False), (sw, sh, True)):
            for cand in label_candidates(box, size_w, size_h):
                if inside(cand, bounds) and not index.hits(_grown(cand, pad)):
                    chosen, short = cand, is_short
                    break
            if chosen is not None:
                break
        if chosen is not None:
            index.add(chosen)
        out.rects.append(chosen)
        out.short.append(short)
    return out


def plate_candidates(seg: Segment, w: float, h: float, steps: int = SIDE_STEPS
                     ) -> list[tuple[float, float]]:
    """Plate centres to try: along the arrow first (t = 0.3..0.7 from the subject), then
    stepped aside, the arrow's own lane side (its right, as lanes are) before the other."""
    return list(_candidates(seg, w, h, steps))


def _candidates(seg: Segment, w: float, h: float, steps: int = SIDE_STEPS
                ) -> Iterator[tuple[float, float]]:
    """plate_candidates, lazily: most plates take one of the first few (every switch lays
    out all of an image's plates before its first frame)."""
    x1, y1, x2, y2 = seg
    dx, dy = x2 - x1, y2 - y1
    length = math.hypot(dx, dy)
    if length < 1e-9:
        yield (x1, y1)
        return
    nx, ny = -dy / length, dx / length  # the lane side (Qt's normalVector direction)
    across = abs(nx) * w / 2 + abs(ny) * h / 2  # half the plate's extent across the arrow
    step = 2 * across
    for k in range(0, steps + 1):
        for sign in ((1,) if k == 0 else (1, -1)):
            off = sign * k * step
            for t in T_STEPS:
                yield (x1 + dx * t + nx * off, y1 + dy * t + ny * off)


def place_plates(segments: Sequence[Segment], sizes: Sequence[tuple[float, float]],
                 obstacles: Sequence[Rect] = (), bounds: Rect | None = None, pad: float = 0.0
                 ) -> list[Rect | None]:
    """Greedy placement in the order given (the caller puts selected and flagged arrows
    first): each plate takes its first candidate that overlaps no placed plate and no
    obstacle (box labels); None where none is free."""
    cell = max((max(s) for s in sizes), default=1.0) * 2
    index = RectIndex(cell)
    for r in obstacles:
        index.add(r)
    return [place_plate(seg, w, h, bounds, index, pad)
            for seg, (w, h) in zip(segments, sizes, strict=True)]


def place_plate(seg: Segment, w: float, h: float, bounds: Rect | None, taken: RectIndex,
                pad: float) -> Rect | None:
    """The first candidate spot of a w x h plate along ``seg`` inside ``bounds`` that hits
    nothing in ``taken`` (which then holds it), or None; the full layout and the edit's
    incremental one place each plate by this one rule."""
    for cx, cy in _candidates(seg, w, h):
        cand = (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        if inside(cand, bounds) and not taken.hits(_grown(cand, pad)):
            taken.add(cand)
            return cand
    return None


def any_overlap(rects: Sequence[Rect]) -> tuple[int, int] | None:
    """The first pair of overlapping rectangles (by index), or None: what tests assert on."""
    for i, a in enumerate(rects):
        for j in range(i + 1, len(rects)):
            if overlaps(a, rects[j]):
                return (i, j)
    return None
