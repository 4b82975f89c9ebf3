"""Drive the real main window offscreen on an N-image feeding dataset; print one JSON line.

python benchmarks/bench_gui.py [--images N]     (default 20,000)

The dataset (reused between runs) has N 1920x1080 JPEG frames (hard links to a few rendered
frames, so the disk holds only those) and a VOC file with 4 boxes and 12 relations for two thirds
of them. Figures: open_dir_s (until the first image's pixels are shown), status_scan_s (until
every file's status is known), next_image_ms (median of 30 switches, cold and prefetched),
save_ms (median), paint_ms (full repaint with 300 boxes and 3,000 arrows) and rss_mb.

If LabelImg 1.8.6 is importable (a benchmark-only install: pip install labelImg==1.8.6), the same
files are opened in it in this run and the ratios are printed too.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import statistics
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PyQt5.QtCore import QCoreApplication, QSettings  # noqa: E402
from PyQt5.QtWidgets import QApplication  # noqa: E402

from labelimg_rel.demo import _draw_frame, demo_camera  # noqa: E402
from labelimg_rel.formats.voc import to_voc_bytes  # noqa: E402
from labelimg_rel.model import ImageAnnotation  # noqa: E402
from labelimg_rel.spatial import all_pair_relations  # noqa: E402

W, H = 1920, 1080
SWITCHES = 30


def generate(root: str, n: int) -> tuple[str, str]:
    images, labels = os.path.join(root, "images"), os.path.join(root, "labels")
    marker = os.path.join(root, f".complete-{n}")
    if os.path.exists(marker):
        return images, labels
    os.makedirs(images, exist_ok=True)
    os.makedirs(labels, exist_ok=True)
    rng = random.Random(1)
    frames = []
    for k in range(6):
        img, drawn = _draw_frame(rng, k * 0.7, W, H, demo_camera(W, H))
        path = os.path.join(root, f"frame{k}.jpg")
        img.save(path, quality=90)
        frames.append((path, drawn))
    for i in range(n):
        name = f"{1650000000000000000 + i * 200_000_000}.jpg"
        src, drawn = frames[i % len(frames)]
        target = os.path.join(images, name)
        if not os.path.exists(target):
            os.link(src, target)
        if i % 3 == 2:
            continue
        ann = ImageAnnotation(filename=name, width=W, height=H, verified=i % 6 == 0)
        for label, rect in drawn:
            ann.add_box(label, rect)
        for s, p, o in all_pair_relations(list(ann.boxes.values())):
            ann.add_relation(s, p, o)
        with open(os.path.join(labels, name[:-4] + ".xml"), "wb") as fh:
            fh.write(to_voc_bytes(ann))
    open(marker, "w").close()
    return images, labels


def wait(predicate, timeout: float = 120.0) -> float:  # noqa: ANN001
    start = time.perf_counter()
    while not predicate():
        QCoreApplication.processEvents()
        if time.perf_counter() - start > timeout:
            raise TimeoutError
        time.sleep(0.0005)
    return time.perf_counter() - start


def rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def heavy_annotation() -> ImageAnnotation:
    rng = random.Random(2)
    ann = ImageAnnotation(filename="heavy.jpg", width=W, height=H)
    for _ in range(300):
        x, y = rng.randint(0, W - 80), rng.randint(0, H - 60)
        ann.add_box("red container", (x, y, x + rng.randint(20, 80), y + rng.randint(20, 60)))
    ids = list(ann.boxes)
    while len(ann.relations) < 3000:
        s, o = rng.sample(ids, 2)
        if ann.find_relation(s, "left of", o) is None:
            ann.add_relation(s, "left of", o)
    return ann


def advance(window) -> None:  # noqa: ANN001
    """Like D, but wraps around at the end so small datasets work too."""
    names = window.dataset.images
    if window.current == names[-1]:
        window.open_image(names[0])
    else:
        window.step(1)


def measure_ours(app: QApplication, images: str, labels: str) -> dict[str, float]:
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    window = MainWindow(load_label_set())
    window.resize(1600, 1000)
    window.show()
    app.processEvents()
    shown: list[str] = []
    window.image_shown.connect(shown.append)
    t0 = time.perf_counter()
    window.open_dir(images, labels)
    wait(lambda: bool(shown))
    open_s = time.perf_counter() - t0
    wait(window.files_panel.model.scan_complete)
    status_s = time.perf_counter() - t0
    window.loader.settle()
    cold, warm = [], []
    for _ in range(SWITCHES):
        window.loader.clear()
        window.loader.settle()
        shown.clear()
        t = time.perf_counter()
        advance(window)
        wait(lambda: bool(shown))
        cold.append((time.perf_counter() - t) * 1e3)
    for _ in range(SWITCHES):
        window.loader.settle()  # the neighbours are prefetched by now
        shown.clear()
        t = time.perf_counter()
        advance(window)
        wait(lambda: bool(shown))
        warm.append((time.perf_counter() - t) * 1e3)
    saves = []
    for _ in range(SWITCHES):
        window.editor.toggle_verified()
        t = time.perf_counter()
        window.save()
        saves.append((time.perf_counter() - t) * 1e3)
    window.doc.load(heavy_annotation(), "heavy.jpg", None)
    app.processEvents()
    paints = []
    for _ in range(10):
        t = time.perf_counter()
        window.view.viewport().grab()
        paints.append((time.perf_counter() - t) * 1e3)
    wait(window.files_panel.model.review_complete, timeout=600)
    review_s = time.perf_counter() - t0
    out = {"open_dir_s": round(open_s, 3), "status_scan_s": round(status_s, 3),
           "review_scan_s": round(review_s, 2),
           "next_image_ms": round(statistics.median(cold), 1),
           "next_image_prefetched_ms": round(statistics.median(warm), 1),
           "save_ms": round(statistics.median(saves), 2),
           "paint_ms": round(statistics.median(paints), 1), "rss_mb": round(rss_mb(), 1)}
    window.autosave_action.setChecked(False)
    window.doc.mark_saved()
    window.close()
    app.processEvents()
    return out


def measure_labelimg(app: QApplication, images: str, labels: str) -> dict[str, float] | None:
    try:
        from labelImg.labelImg import MainWindow as LabelImgWindow
    except ImportError:
        return None
    home = tempfile.mkdtemp()
    os.environ["HOME"] = home  # LabelImg pickles its settings into ~/.labelImgSettings.pkl
    classes = os.path.join(home, "classes.txt")
    with open(classes, "w") as fh:
        fh.write("red container\norange container\nyellow container\nrobot manipulator\n")
    win = LabelImgWindow(None, classes, labels)
    win.resize(1600, 1000)
    win.show()
    app.processEvents()
    t = time.perf_counter()
    win.import_dir_images(images)
    app.processEvents()
    open_s = time.perf_counter() - t
    switches = []
    for _ in range(SWITCHES):
        t = time.perf_counter()
        win.open_next_image()
        app.processEvents()
        switches.append((time.perf_counter() - t) * 1e3)
    saves = []
    target = os.path.join(home, "out.xml")
    with contextlib.redirect_stdout(io.StringIO()):  # LabelImg prints every save
        for _ in range(SWITCHES):
            t = time.perf_counter()
            win._save_file(target)
            saves.append((time.perf_counter() - t) * 1e3)
    win.dirty = False
    win.close()
    return {"open_dir_s": round(open_s, 3), "next_image_ms": round(statistics.median(switches), 1),
            "save_ms": round(statistics.median(saves), 2)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--images", type=int, default=20_000)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    p.add_argument("--no-labelimg", action="store_true")
    a = p.parse_args()
    root = os.path.join(a.dir, f"gui_{a.images}")
    images, labels = generate(root, a.images)
    settings = tempfile.mkdtemp()
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, settings)
    app = QApplication(sys.argv[:1])
    result: dict[str, object] = {"images": a.images, **measure_ours(app, images, labels)}
    theirs = None if a.no_labelimg else measure_labelimg(app, images, labels)
    if theirs:
        result["labelimg"] = theirs
        result["ratios"] = {k: round(result[k] / theirs[k], 3) for k in
                            ("open_dir_s", "next_image_ms", "save_ms") if theirs[k]}
        result["ratios"]["next_image_prefetched_ms"] = round(
            result["next_image_prefetched_ms"] / theirs["next_image_ms"], 3)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
