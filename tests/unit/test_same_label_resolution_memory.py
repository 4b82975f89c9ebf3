"""Resolving a repeated label in a crowded reference file costs memory for the candidate pairs,
not for every ordered pair of boxes (10,000 boxes asked for about 800 MB before)."""

import json
import tracemalloc

from labelimg_rel.formats.reference import parse_reference, to_reference
from labelimg_rel.model import ImageAnnotation

W, H = 20000, 20000
N = 6000  # every ordered pair as Python strings: 36M cells, about 290 MB


def crowded_frame() -> ImageAnnotation:
    ann = ImageAnnotation(filename="f.jpg", width=W, height=H)
    for k in range(N):
        x, y = (k % 100) * 190, (k // 100) * 190
        ann.add_box(f"thing{k}", (x, y, x + 100, y + 100))
    # two cups: which one a relation means is decided by geometry
    left = ann.add_box("cup", (10, 19000, 110, 19100))
    right = ann.add_box("cup", (19000, 19000, 19100, 19100))
    anchor = ann.add_box("plate", (9000, 19000, 9100, 19100))
    ann.add_relation(left.id, "left of", anchor.id)
    ann.add_relation(right.id, "right of", anchor.id)
    return ann


def test_a_repeated_label_among_thousands_of_boxes_resolves_in_little_memory():
    data = json.dumps(to_reference([crowded_frame()])).encode()
    tracemalloc.start()
    try:
        [ann] = parse_reference(data, "f.json", lambda _name: (W, H))
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    cups = {b.id: b for b in ann.boxes.values() if b.label == "cup"}
    meant = {(cups[r.subject_id].xmin, r.predicate) for r in ann.relations.values()}
    assert meant == {(10, "left of"), (19000, "right of")}  # geometry picked the right cups
    assert peak < 120 * 2**20, f"peak {peak / 2**20:.0f} MB"
