"""What the locked, history-keeping save costs against a bare atomic write, and what fresh
lookups cost against the old cached folder listing.

python benchmarks/bench_saves.py [--files N] [--boxes B]

Writes N VOC files of B boxes (every ordered pair related) three ways: ``write_voc`` (atomic:
temp, fsync, rename), ``Dataset.save`` with the history off (lock + stamp check + rename) and
``Dataset.save`` with the history on (the replaced and the new version kept); then times
``quick_info`` over the folder (one stat per candidate name). Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time

from PIL import Image

from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def frame(name: str, boxes: int) -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=640, height=480)
    for k in range(boxes):
        ann.add_box("red container", (5 + 6 * k, 5, 30 + 6 * k, 40))
    for s in range(1, boxes + 1):
        for o in range(1, boxes + 1):
            if s != o:
                ann.add_relation(s, "left of" if s < o else "right of", o)
    return ann


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--files", type=int, default=300)
    p.add_argument("--boxes", type=int, default=6)
    a = p.parse_args()
    out: dict[str, object] = {"files": a.files, "boxes": a.boxes,
                              "loadavg_1min": round(os.getloadavg()[0], 2)}
    with tempfile.TemporaryDirectory() as tmp:
        names = [f"f{i:05d}.png" for i in range(a.files)]
        for name in names:
            Image.new("RGB", (8, 8)).save(os.path.join(tmp, name))
        anns = {n: frame(n, a.boxes) for n in names}
        start = time.perf_counter()
        for name in names:
            write_voc(anns[name], os.path.join(tmp, name.replace(".png", ".xml")))
        out["write_voc_ms_per_file"] = round((time.perf_counter() - start) * 1e3 / a.files, 3)
        for label, versions in (("save_no_history", "0"), ("save_with_history", "50")):
            os.environ["LABELIMG_REL_HISTORY_VERSIONS"] = versions
            dataset = Dataset(tmp)
            for name in names:
                dataset.load(name)
            start = time.perf_counter()
            for name in names:
                anns[name].verified = not anns[name].verified  # a real change every time
                dataset.save(name, anns[name])
            out[f"{label}_ms_per_file"] = round((time.perf_counter() - start) * 1e3 / a.files, 3)
        start = time.perf_counter()
        infos = [dataset.quick_info(n) for n in names]
        out["quick_info_ms_per_file"] = round((time.perf_counter() - start) * 1e3 / a.files, 3)
        assert all(i.relations == a.boxes * (a.boxes - 1) for i in infos)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
