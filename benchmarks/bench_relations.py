"""Relation bookkeeping on a crowded frame: python benchmarks/bench_relations.py [--boxes N]

Builds an N-box frame (default 300: 89,700 ordered pairs), suggests a predicate for every pair,
adds them all (what ``suggest --write`` and G + Enter do), then reviews the fully related frame
with and without the geometry check, and saves + re-reads it as VOC. Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import random
import time

from labelimg_rel.formats.voc import parse_voc, to_voc_bytes
from labelimg_rel.model import ImageAnnotation, LabelSet
from labelimg_rel.review import review
from labelimg_rel.spatial import DEFAULT_INVERSES, suggest_missing


def crowded_frame(boxes: int, seed: int = 0) -> ImageAnnotation:
    rng = random.Random(seed)
    ann = ImageAnnotation(filename="crowded.jpg", width=1920, height=1080)
    for k in range(boxes):
        x, y = rng.randrange(0, 1880), rng.randrange(0, 1040)
        ann.add_box(f"object {k % 7}", (x, y, x + rng.randrange(5, 40), y + rng.randrange(5, 40)))
    return ann


def run(boxes: int) -> dict[str, float | int]:
    ann = crowded_frame(boxes)
    t0 = time.perf_counter()
    missing = suggest_missing(ann)
    t1 = time.perf_counter()
    for s, pred, o in missing:
        ann.add_relation(s, pred, o)
    t2 = time.perf_counter()
    labels = LabelSet(sorted({b.label for b in ann.boxes.values()}), list(DEFAULT_INVERSES),
                      dict(DEFAULT_INVERSES))
    issues = review(ann, labels)
    t3 = time.perf_counter()
    geo_issues = review(ann, labels, geometry=True)
    t4 = time.perf_counter()
    data = to_voc_bytes(ann)
    back = parse_voc(data)
    t5 = time.perf_counter()
    assert len(back.relations) == len(missing)
    return {"boxes": boxes, "relations": len(missing),
            "suggest_s": round(t1 - t0, 4), "add_all_s": round(t2 - t1, 4),
            "suggest_and_add_s": round(t2 - t0, 4), "review_s": round(t3 - t2, 4),
            "review_geometry_s": round(t4 - t3, 4), "issues": len(issues) + len(geo_issues),
            "voc_roundtrip_s": round(t5 - t4, 4), "voc_mb": round(len(data) / 2**20, 2)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--boxes", type=int, default=300)
    a = p.parse_args()
    print(json.dumps(run(a.boxes)))


if __name__ == "__main__":
    main()
