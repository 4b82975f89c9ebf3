"""VG export speed against a bare lxml parse of the same files, on varied folders.

python benchmarks/bench_export.py [--sizes 2000,10000] [--repeat R] [--seed S]

For each size N, generates (or reuses) a folder of N frames drawn with a seed, as real folders
mix them: 1-40 boxes, relation densities from none to every ordered pair, known and unknown
labels (and predicates), frame sizes from 640x480 to 4K; 55 % saved by us (VOC with relations),
15 % written by LabelImg (its PascalVocWriter where the [interop] extra is installed, else the
same XML shape; no relations), 15 % reference JSON files, 15 % YOLO files beside classes.txt.
Every file is read once first (warm page cache). Then R interleaved runs of: parsing every
annotation file bare (lxml for XML, json.loads for JSON, splitting lines for YOLO: one process),
the VG export (worker processes for >= 2000 files), the same export in this process only (a
ratio that shared cores cannot skew: both sides use one core; also in CPU time, ``*_cpu``), and
the VG + SGG export; then one pass reading each file with our reader, timed by format (where the
export's time goes). Prints one JSON line per size of medians, the mix, and the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import statistics
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable

from lxml import etree
from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bare_io import load_avg

from labelimg_rel import export
from labelimg_rel.dataset import Dataset
from labelimg_rel.export import ExportOptions, export_vg
from labelimg_rel.formats.fast_json import FAST_JSON
from labelimg_rel.formats.reference import to_reference
from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.formats.yolo import CLASSES_FILE, yolo_text
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set

KNOWN = ["red container", "orange container", "yellow container", "robot manipulator"]
UNKNOWN = ["schüssel", "cup", "gripper_finger", "box #2"]  # labels of the users' own
PREDICATES = ["left of", "right of", "above", "below", "in front of", "holding"]
SIZES = [(640, 480), (1280, 720), (1920, 1080), (3840, 2160)]
FORMATS = [("ours", 0.55), ("labelimg", 0.15), ("reference", 0.15), ("yolo", 0.15)]
VERSION = 2  # bump when the generator changes: a cached folder of another version is redone


def frame(rng: random.Random, name: str) -> ImageAnnotation:
    """One frame of the mix: its size, boxes and relations drawn from ``rng``."""
    w, h = rng.choice(SIZES)
    ann = ImageAnnotation(filename=name, width=w, height=h, verified=rng.random() < 0.5)
    for _ in range(rng.choice([1, 2, 3, 4, 4, 6, 8, 12, 20, 30, 40])):
        label = rng.choice(KNOWN) if rng.random() < 0.85 else rng.choice(UNKNOWN)
        bw, bh = rng.randint(8, max(9, w // 4)), rng.randint(8, max(9, h // 4))
        x, y = rng.randint(0, w - bw - 1), rng.randint(0, h - bh - 1)
        ann.add_box(label, (x, y, x + bw, y + bh), difficult=rng.random() < 0.05)
    ids = list(ann.boxes)
    pairs = [(s, o) for s in ids for o in ids if s != o]
    density = rng.choice([0.0, 0.0, 0.1, 0.3, 0.5, 1.0])  # none .. every ordered pair
    for s, o in rng.sample(pairs, round(density * len(pairs))):
        ann.add_relation(s, rng.choice(PREDICATES), o)
    return ann


def labelimg_xml(ann: ImageAnnotation, image_path: str) -> bytes:
    """The file LabelImg writes for ``ann``'s boxes (it keeps no relations)."""
    try:
        from libs.pascal_voc_io import PascalVocWriter  # the [interop] extra
    except ImportError:
        return _labelimg_shape(ann, image_path)
    writer = PascalVocWriter(os.path.basename(os.path.dirname(image_path)), ann.filename,
                             [ann.height, ann.width, 3], local_img_path=image_path)
    writer.verified = ann.verified
    for b in ann.boxes.values():
        writer.add_bnd_box(int(b.xmin), int(b.ymin), int(b.xmax), int(b.ymax), b.label,
                           int(b.difficult))
    out = image_path.rsplit(".", 1)[0] + ".labelimg.tmp"
    writer.save(out)
    with open(out, "rb") as fh:
        data = fh.read()
    os.remove(out)
    return data


def _labelimg_shape(ann: ImageAnnotation, image_path: str) -> bytes:
    """LabelImg's XML layout (folder, filename, path, source, size, segmented, objects)."""
    root = etree.Element("annotation", verified="yes" if ann.verified else "no")
    for tag, text in (("folder", os.path.basename(os.path.dirname(image_path))),
                      ("filename", ann.filename), ("path", image_path)):
        etree.SubElement(root, tag).text = text
    etree.SubElement(etree.SubElement(root, "source"), "database").text = "Unknown"
    size = etree.SubElement(root, "size")
    for tag, v in (("width", ann.width), ("height", ann.height), ("depth", 3)):
        etree.SubElement(size, tag).text = str(v)
    etree.SubElement(root, "segmented").text = "0"
    for b in ann.boxes.values():
        obj = etree.SubElement(root, "object")
        for tag, text in (("name", b.label), ("pose", "Unspecified"), ("truncated", "0"),
                          ("difficult", str(int(b.difficult)))):
            etree.SubElement(obj, tag).text = text
        box = etree.SubElement(obj, "bndbox")
        for tag, v in (("xmin", b.xmin), ("ymin", b.ymin), ("xmax", b.xmax), ("ymax", b.ymax)):
            etree.SubElement(box, tag).text = str(int(v))
    return etree.tostring(root, pretty_print=True, encoding="utf-8")


def generate(folder: str, n: int, seed: int) -> Counter[str]:
    """The folder of ``n`` frames (kept and reused for the same n, seed and VERSION); returns
    how many files of each format it holds."""
    marker = os.path.join(folder, f".complete-{n}-{seed}-v{VERSION}")
    if os.path.exists(marker):
        with open(marker, encoding="utf-8") as fh:
            return Counter(json.load(fh))
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    rng = random.Random(seed)
    templates: dict[tuple[int, int], bytes] = {}  # one real image per frame size, copied
    classes = KNOWN + UNKNOWN
    mix: Counter[str] = Counter()
    for i in range(n):
        name = f"{1650000000000000000 + i * 200_000_000}.png"
        ann = frame(rng, name)
        size = (ann.width, ann.height)
        if size not in templates:
            scratch = os.path.join(folder, ".template.png")
            Image.new("L", size).save(scratch)
            with open(scratch, "rb") as fh:
                templates[size] = fh.read()
            os.remove(scratch)
        image = os.path.join(folder, name)
        with open(image, "wb") as fh:
            fh.write(templates[size])
        kind = rng.choices([f for f, _ in FORMATS], [p for _, p in FORMATS])[0]
        mix[kind] += 1
        stem = image[:-4]
        if kind == "ours":
            data, ext = to_voc_bytes(ann), ".xml"
        elif kind == "labelimg":
            data, ext = labelimg_xml(ann, image), ".xml"
        elif kind == "reference":
            data, ext = json.dumps(to_reference([ann]), indent=2).encode(), ".json"
        else:
            data, ext = yolo_text(ann, classes).encode(), ".txt"
        with open(stem + ext, "wb") as fh:
            fh.write(data)
    with open(os.path.join(folder, CLASSES_FILE), "w", encoding="utf-8") as fh:
        fh.write("".join(f"{c}\n" for c in classes))
    with open(marker, "w", encoding="utf-8") as fh:
        json.dump(mix, fh)
    return mix


def annotation_files(folder: str) -> list[str]:
    return sorted(os.path.join(folder, n) for n in os.listdir(folder)
                  if n.endswith((".xml", ".json", ".txt")) and n != CLASSES_FILE)


def bare_parse(files: list[str]) -> Callable[[], None]:
    """Reading every annotation file with nothing of ours: lxml (safe parser), json.loads,
    YOLO's lines split into numbers."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True)

    def run() -> None:
        for path in files:
            if path.endswith(".xml"):
                etree.parse(path, parser)
            elif path.endswith(".json"):
                with open(path, "rb") as fh:
                    json.loads(fh.read())
            else:
                with open(path, encoding="utf-8") as fh:
                    [[float(v) for v in line.split()] for line in fh]
    return run


def in_this_process(fn: Callable[[], object]) -> Callable[[], None]:
    def run() -> None:
        saved = export.PARALLEL_MIN
        export.PARALLEL_MIN = 1 << 62
        try:
            fn()
        finally:
            export.PARALLEL_MIN = saved
    return run


def timed(fn: Callable[[], object]) -> tuple[float, float]:
    """Wall and CPU seconds (this process) of ``fn()``."""
    t, c = time.perf_counter(), time.process_time()
    fn()
    return time.perf_counter() - t, time.process_time() - c


def measure(folder: str, out: str, repeat: int, steps: tuple[str, ...] | None = None
            ) -> dict[str, float]:
    """Medians (wall; the one-process ratio in CPU time too) of the export steps and of the
    bare parse of the same files, interleaved ``repeat`` times."""
    files = annotation_files(folder)
    for path in files:  # warm the page cache: every timed step reads the same bytes from memory
        with open(path, "rb") as fh:
            fh.read()
    ds = Dataset(folder)
    labels = load_label_set()
    table: dict[str, Callable[[], object]] = {
        "bare_parse_s": bare_parse(files),
        "vg_export_s": lambda: export_vg(ds, out, labels),
        "vg_one_process_s": in_this_process(lambda: export_vg(ds, out, labels)),
        "vg_sgg_export_s": lambda: export_vg(ds, out, labels,
                                             ExportOptions(sgg=True, test_fraction=0.2)),
    }
    chosen = {k: v for k, v in table.items() if steps is None or k in steps}
    times: dict[str, list[float]] = {k: [] for k in chosen}
    cpu: dict[str, list[float]] = {k: [] for k in chosen}
    for _ in range(max(1, repeat)):
        for key, fn in chosen.items():
            wall, used = timed(fn)
            times[key].append(wall)
            cpu[key].append(used)
    med = {k: statistics.median(v) for k, v in times.items()}
    med.update({k[:-2] + "_cpu_s": statistics.median(v) for k, v in cpu.items()})
    return med


def read_ms_by_format(folder: str) -> dict[str, float]:
    """Where the export's time goes: ms per file to read one image's annotation (our reader,
    in this process), by the format of its file, one pass."""
    ds = Dataset(folder)
    kinds = {".xml": "xml", ".json": "reference", ".txt": "yolo"}
    times: dict[str, list[float]] = {}
    for name in ds.images:
        t = time.perf_counter()
        _ann, path = ds.load(name, remember=False)
        took = time.perf_counter() - t
        kind = kinds.get(os.path.splitext(path or "")[1], "none")
        times.setdefault(kind, []).append(took)
    return {k: round(1e3 * sum(v) / len(v), 2) for k, v in sorted(times.items())}


def run_size(base: str, n: int, repeat: int, seed: int) -> dict[str, object]:
    folder = os.path.join(base, f"export_mix_{n}")
    mix = generate(folder, n, seed)
    before = load_avg()
    med = measure(folder, os.path.join(base, f"export_mix_{n}_out"), repeat)
    with open(os.path.join(base, f"export_mix_{n}_out", "scene_graphs.json"), "rb") as fh:
        graphs = json.loads(fh.read())
    parse_s = med["bare_parse_s"]
    return {
        "images": n, "seed": seed, "repeats": max(1, repeat), "page_cache": "warm",
        "cpus": os.cpu_count(), "mix": dict(sorted(mix.items())),
        "objects": sum(len(g["objects"]) for g in graphs),
        "relationships": sum(len(g["relationships"]) for g in graphs),
        "load_avg_1m_before_after": [before, load_avg()],
        "json_encoder": "orjson" if FAST_JSON else "json",
        **{k: round(v, 3) for k, v in med.items()},
        "vg_images_per_s": round(n / med["vg_export_s"]),
        "parse_images_per_s": round(n / parse_s),
        "vg_to_parse_ratio": round(med["vg_export_s"] / parse_s, 2),
        "vg_one_process_to_parse_ratio": round(med["vg_one_process_s"] / parse_s, 2),
        "vg_one_process_to_parse_ratio_cpu": round(med["vg_one_process_cpu_s"]
                                                   / med["bare_parse_cpu_s"], 2),
        "vg_sgg_to_parse_ratio": round(med["vg_sgg_export_s"] / parse_s, 2),
        "read_ms_per_file_by_format": read_ms_by_format(folder)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--sizes", default="2000,10000", help="comma-separated image counts")
    p.add_argument("--images", type=int, help="one size (same as --sizes N)")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--seed", type=int, default=27)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    sizes = [a.images] if a.images else [int(s) for s in a.sizes.split(",") if s.strip()]
    for n in sizes:
        print(json.dumps(run_size(a.dir, n, a.repeat, a.seed)), flush=True)


if __name__ == "__main__":
    main()
