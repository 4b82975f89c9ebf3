"""The plate layout kept between runs (plate_state.py): a remembered state places nothing, an
edit places only what it moved, and the result never overlaps."""

import random

from labelimg_rel.gui.canvas.plate_layout import any_overlap, overlaps
from labelimg_rel.gui.canvas.plate_state import PlateState

BOUNDS = (0.0, 0.0, 1000.0, 800.0)
LABEL = ((60.0, 14.0), (20.0, 14.0))
PLATE = (50.0, 14.0)


def _boxes(n: int, seed: int = 1) -> dict[int, tuple[float, float, float, float]]:
    rng = random.Random(seed)
    out = {}
    for k in range(1, n + 1):
        x, y = rng.uniform(20, 880), rng.uniform(40, 700)
        out[k] = (x, y, x + rng.uniform(40, 100), y + rng.uniform(30, 80))
    return out


def _inputs(boxes):
    """Labels of every box, plates of every ordered pair (centre to centre), in id order."""
    labels = [(k, (r, *LABEL)) for k, r in sorted(boxes.items())]
    plates = []
    for s, a in sorted(boxes.items()):
        for o, b in sorted(boxes.items()):
            if s != o:
                seg = ((a[0] + a[2]) / 2, (a[1] + a[3]) / 2, (b[0] + b[2]) / 2,
                       (b[1] + b[3]) / 2)
                plates.append(((s, o), (seg, PLATE)))
    return labels, plates


def _all_rects(out):
    return [r for r, _short in out.labels.values() if r is not None] + \
        [r for r in out.plates.values() if r is not None]


def test_a_remembered_state_places_nothing_and_gives_the_same_layout():
    state = PlateState()
    first_boxes, other_boxes = _boxes(4, seed=1), _boxes(4, seed=2)
    first = state.layout(*_inputs(first_boxes), BOUNDS, 2.0)
    assert first.placed_plates == 12 and first.placed_labels == 4
    state.layout(*_inputs(other_boxes), BOUNDS, 2.0)  # another image
    again = state.layout(*_inputs(first_boxes), BOUNDS, 2.0)  # back to the first
    assert (again.placed_labels, again.placed_plates) == (0, 0)
    assert again.plates == first.plates and again.labels == first.labels


def test_an_edit_places_only_the_plates_whose_arrows_moved():
    state = PlateState()
    boxes = _boxes(5)
    before = state.layout(*_inputs(boxes), BOUNDS, 2.0)
    x1, y1, x2, y2 = boxes[3]
    boxes[3] = (x1 + 7, y1 + 4, x2 + 7, y2 + 4)  # box 3 nudged
    after = state.layout(*_inputs(boxes), BOUNDS, 2.0)
    moved = {key for key in after.plates if 3 in key}
    hidden = {key for key, r in before.plates.items() if r is None and key not in moved}
    assert after.placed_labels == 1  # box 3's own label only
    assert after.placed_plates <= len(moved) + len(hidden) + 2  # + any its label covered
    assert after.placed_plates < len(after.plates) // 2
    kept = [key for key in after.plates if key not in moved and before.plates[key] is not None]
    assert sum(after.plates[k] == before.plates[k] for k in kept) >= len(kept) - 2
    assert any_overlap(_all_rects(after)) is None


def test_a_plate_under_a_moved_label_is_placed_again_elsewhere():
    state = PlateState()
    labels = [(1, ((100.0, 100.0, 200.0, 160.0), *LABEL))]
    # One plate on an arrow far from box 1, its candidates all clear of the label at first.
    plates = [("far", ((400.0, 300.0, 600.0, 300.0), PLATE))]
    before = state.layout(labels, plates, BOUNDS, 0.0)
    far = before.plates["far"]
    assert far is not None
    # Box 1 moves so that its label (above its top-left corner) lands on that plate.
    box = (far[0], far[3] + 1.0, far[0] + 100.0, far[3] + 61.0)
    after = state.layout([(1, (box, *LABEL))], plates, BOUNDS, 0.0)
    label = after.labels[1][0]
    assert label is not None and after.placed_plates == 1
    assert after.plates["far"] is None or not overlaps(after.plates["far"], label)


def test_a_new_priority_order_lays_everything_out_again():
    """A selection or a focused box reorders the plates: the good spots go by the new order."""
    state = PlateState()
    labels, plates = _inputs(_boxes(4))
    state.layout(labels, plates, BOUNDS, 2.0)
    again = state.layout(labels, list(reversed(plates)), BOUNDS, 2.0)
    assert again.placed_plates == len(plates)
    fresh = PlateState().layout(labels, list(reversed(plates)), BOUNDS, 2.0)
    assert again.plates == fresh.plates


def test_random_edits_never_leave_two_rects_overlapping():
    rng = random.Random(5)
    state = PlateState()
    boxes = _boxes(6, seed=3)
    for _ in range(60):
        k = rng.choice(sorted(boxes))
        if rng.random() < 0.15 and len(boxes) > 2:
            del boxes[k]
        else:
            x1, y1, x2, y2 = boxes[k]
            dx, dy = rng.uniform(-60, 60), rng.uniform(-60, 60)
            boxes[k] = (x1 + dx, y1 + dy, x2 + dx, y2 + dy)
        out = state.layout(*_inputs(boxes), BOUNDS, 2.0)
        assert any_overlap(_all_rects(out)) is None
        assert set(out.plates) == {key for key, _ in _inputs(boxes)[1]}
