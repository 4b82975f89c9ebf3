"""Suggestion accuracy on the demo dataset against its ground truth, with and without the camera.

python benchmarks/bench_suggest.py [--frames N]

Builds an N-frame demo (reused), suggests every relation of each frame from its true boxes alone
and compares with truth/ (whose robot relations follow the end effector, as in SRI-Graph): once
from the box centres, once with the robot at its end effector (the demo's poses synced to the
frame and projected through its camera.json). Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile

from labelimg_rel.camera_io import load_camera
from labelimg_rel.dataset import list_images
from labelimg_rel.demo import write_demo
from labelimg_rel.effector import EffectorPixel, effector_pixels, suggest_with_effector
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.model import ImageAnnotation


def evaluate(truth_dir: str, pixel: EffectorPixel | None = None) -> dict[str, float]:
    hits = {"all": [0, 0], "containers": [0, 0], "robot": [0, 0]}
    for name in sorted(os.listdir(truth_dir)):
        truth = read_voc(os.path.join(truth_dir, name))
        boxes_only = ImageAnnotation(filename=truth.filename, width=truth.width,
                                     height=truth.height)
        for box in truth.boxes.values():
            boxes_only.add_box(box.label, box.rect, box_id=box.id)
        effector = pixel(truth.filename) if pixel is not None else None
        suggested = {(s, o): p for s, p, o in suggest_with_effector(boxes_only,
                                                                    effector=effector)}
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
    truth = os.path.join(out, "truth")
    if not os.path.isfile(os.path.join(out, "camera.json")) or \
            len(os.listdir(truth)) != a.frames:
        shutil.rmtree(out, ignore_errors=True)  # our own cache folder
        write_demo(out, n=a.frames, width=480, height=270)
    images = list_images(os.path.join(out, "images"))
    pixel = effector_pixels(images, load_poses(os.path.join(out, "poses.csv")),
                            load_camera(os.path.join(out, "camera.json")), interpolate=True)
    without = evaluate(truth)
    with_camera = evaluate(truth, pixel)
    print(json.dumps({"frames": a.frames, **without,
                      **{f"camera_{k}": v for k, v in with_camera.items() if k != "relations"}}))


if __name__ == "__main__":
    main()
