"""VG export speed against a bare lxml parse of the same files.

python benchmarks/bench_export.py [--images N] [--repeat R]   (default 10,000 images with 4 boxes
and 12 relations each, 3 repeats)

Generates (or reuses) N annotation files with placeholder image files and reads every file once
(so the page cache is warm for all that is timed), then measures R times, interleaved: parsing
every file with bare lxml (one process), the VG export (worker processes for >= 2000 files), the
same export in this process only (a ratio that shared cores cannot skew: both sides use one
core), and the VG + SGG export. Prints one JSON line of medians with the load average, since
other processes on the machine slow the multi-process export more than the one-core parse; the
one-process ratio is also given in CPU time of this process (``*_cpu``), which other processes
disturb least.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import tempfile
import time

from lxml import etree

from labelimg_rel import export
from labelimg_rel.dataset import Dataset
from labelimg_rel.export import ExportOptions, export_vg
from labelimg_rel.formats.fast_json import FAST_JSON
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


def timed(fn) -> tuple[float, float]:  # noqa: ANN001
    """Wall and CPU seconds (this process) of ``fn()``."""
    t, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - t, time.process_time() - c


def in_this_process(fn):  # noqa: ANN001, ANN201
    def run() -> None:
        saved = export.PARALLEL_MIN
        export.PARALLEL_MIN = 1 << 62
        try:
            fn()
        finally:
            export.PARALLEL_MIN = saved
    return run


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--images", type=int, default=10_000)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    folder = os.path.join(a.dir, f"export_{a.images}")
    generate(folder, a.images)
    xmls = [os.path.join(folder, n) for n in os.listdir(folder) if n.endswith(".xml")]
    for x in xmls:  # warm the page cache: every timed step reads the same bytes from memory
        with open(x, "rb") as fh:
            fh.read()
    parser = etree.XMLParser(resolve_entities=False, no_network=True)
    load_before = os.getloadavg()[0]
    ds = Dataset(folder)
    labels = load_label_set()
    out = os.path.join(a.dir, f"export_{a.images}_out")
    steps = {
        "bare_parse_s": lambda: [etree.parse(x, parser) for x in xmls],
        "vg_export_s": lambda: export_vg(ds, out, labels),
        "vg_one_process_s": in_this_process(lambda: export_vg(ds, out, labels)),
        "vg_sgg_export_s": lambda: export_vg(ds, out, labels,
                                             ExportOptions(sgg=True, test_fraction=0.2)),
    }
    times: dict[str, list[float]] = {k: [] for k in steps}
    cpu: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(max(1, a.repeat)):
        for key, fn in steps.items():
            wall, used = timed(fn)
            times[key].append(wall)
            cpu[key].append(used)
    med = {k: statistics.median(v) for k, v in times.items()}
    med_cpu = {k: statistics.median(cpu[k]) for k in ("bare_parse_s", "vg_one_process_s")}
    n = len(xmls)
    parse_s = med["bare_parse_s"]
    print(json.dumps({
        "images": n, "repeats": max(1, a.repeat), "page_cache": "warm",
        "cpus": os.cpu_count(),
        "load_avg_1m_before_after": [round(load_before, 2), round(os.getloadavg()[0], 2)],
        "json_encoder": "orjson" if FAST_JSON else "json",
        **{k: round(v, 3) for k, v in med.items()},
        "vg_images_per_s": round(n / med["vg_export_s"]),
        "parse_images_per_s": round(n / parse_s),
        "vg_to_parse_ratio": round(med["vg_export_s"] / parse_s, 2),
        "vg_one_process_to_parse_ratio": round(med["vg_one_process_s"] / parse_s, 2),
        "vg_one_process_to_parse_ratio_cpu": round(med_cpu["vg_one_process_s"]
                                                   / med_cpu["bare_parse_s"], 2),
        "vg_sgg_to_parse_ratio": round(med["vg_sgg_export_s"] / parse_s, 2)}))


if __name__ == "__main__":
    main()
