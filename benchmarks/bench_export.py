"""VG export speed against a bare lxml parse of the same files.

python benchmarks/bench_export.py [--images N]   (default 10,000 images, 4 boxes, 12 relations)

Generates (or reuses) N annotation files with placeholder image files, then measures in one run:
parsing every file with bare lxml, the VG export, and the VG + SGG export. Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time

from lxml import etree

from labelimg_rel.dataset import Dataset
from labelimg_rel.export import ExportOptions, export_vg
from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.spatial import all_pair_relations

LABELS = ("red container", "orange container", "yellow container", "robot manipulator")


def generate(folder: str, n: int) -> None:
    marker = os.path.join(folder, f".complete-{n}")
    if os.path.exists(marker):
        return
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    for i in range(n):
        name = f"{1650000000000000000 + i * 200_000_000}.jpg"
        ann = ImageAnnotation(filename=name, width=1920, height=1080, verified=i % 2 == 0)
        for k, label in enumerate(LABELS):
            x = 100 + 420 * k + (i % 17)
            ann.add_box(label, (x, 600 - 300 * (k == 3), x + 230, 750 - 300 * (k == 3)))
        for s, p, o in all_pair_relations(list(ann.boxes.values())):
            ann.add_relation(s, p, o)
        open(os.path.join(folder, name), "wb").close()
        with open(os.path.join(folder, name[:-4] + ".xml"), "wb") as fh:
            fh.write(to_voc_bytes(ann))
    open(marker, "w").close()


def timed(fn) -> float:  # noqa: ANN001
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--images", type=int, default=10_000)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    folder = os.path.join(a.dir, f"export_{a.images}")
    generate(folder, a.images)
    xmls = [os.path.join(folder, n) for n in os.listdir(folder) if n.endswith(".xml")]
    parser = etree.XMLParser(resolve_entities=False, no_network=True)
    parse_s = timed(lambda: [etree.parse(x, parser) for x in xmls])
    ds = Dataset(folder)
    labels = load_label_set()
    out = os.path.join(a.dir, f"export_{a.images}_out")
    vg_s = timed(lambda: export_vg(ds, out, labels))
    sgg_s = timed(lambda: export_vg(ds, out, labels, ExportOptions(sgg=True, test_fraction=0.2)))
    n = len(xmls)
    print(json.dumps({
        "images": n, "bare_parse_s": round(parse_s, 3), "vg_export_s": round(vg_s, 3),
        "vg_sgg_export_s": round(sgg_s, 3), "vg_images_per_s": round(n / vg_s),
        "vg_sgg_images_per_s": round(n / sgg_s), "parse_images_per_s": round(n / parse_s),
        "vg_to_parse_ratio": round(vg_s / parse_s, 2),
        "vg_sgg_to_parse_ratio": round(sgg_s / parse_s, 2)}))


if __name__ == "__main__":
    main()
