"""Suggestion accuracy on the demo dataset against its ground truth.

python benchmarks/bench_suggest.py [--frames N]

Builds an N-frame demo (reused), suggests every relation of each frame from its true boxes alone
and compares with truth/ (whose robot relations follow the end effector, as in SRI-Graph).
Prints one JSON line: overall accuracy, accuracy for container-container and robot pairs.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile

from labelimg_rel.demo import write_demo
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import suggest_missing


def evaluate(truth_dir: str) -> dict[str, float]:
    hits = {"all": [0, 0], "containers": [0, 0], "robot": [0, 0]}
    for name in sorted(os.listdir(truth_dir)):
        truth = read_voc(os.path.join(truth_dir, name))
        boxes_only = ImageAnnotation(filename=name, width=truth.width, height=truth.height)
        for box in truth.boxes.values():
            boxes_only.add_box(box.label, box.rect, box_id=box.id)
        suggested = {(s, o): p for s, p, o in suggest_missing(boxes_only)}
        for rel in truth.relations.values():
            robot = "robot" in (truth.boxes[rel.subject_id].label +
                                truth.boxes[rel.object_id].label)
            ok = suggested.get((rel.subject_id, rel.object_id)) == rel.predicate
            for key in ("all", "robot" if robot else "containers"):
                hits[key][0] += ok
                hits[key][1] += 1
    return {f"accuracy_{k}": round(h / n, 4) if n else None for k, (h, n) in hits.items()} | \
        {"relations": hits["all"][1]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--frames", type=int, default=200)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    out = os.path.join(a.dir, f"demo_{a.frames}")
    if not os.path.isdir(os.path.join(out, "truth")) or \
            len(os.listdir(os.path.join(out, "truth"))) != a.frames:
        write_demo(out, n=a.frames, width=480, height=270)
    print(json.dumps({"frames": a.frames, **evaluate(os.path.join(out, "truth"))}))


if __name__ == "__main__":
    main()
