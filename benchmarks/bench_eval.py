"""Scoring a model and loading its predictions into the window, at dataset scale.

python benchmarks/bench_eval.py [--images 10000] [--rels 100] [--no-gui]

Builds (once, cached) a folder of N labelled frames (1920x1080 in their VOC files: three
containers and the robot, 12 relations each; the image files themselves are tiny) and SGB's
custom_prediction.json for them: 20 boxes in SGB's resized input and R relations each, with
all predicate scores, as its custom output writes them. Times `labelimg-rel eval` (in this
process: reading the predictions, reading the labels, scoring) and loading the prediction file
into the window's Predictions dock, and ranking its frames by disagreement (in a worker
process: rank_cpu_s is what the window's own process spent meanwhile, rank_worker_cpu_s the
worker's), and ranking anew once a threshold slider settled (in place). Prints one JSON line
with wall and CPU seconds (the CPU figure is what the wall time is on an idle machine) and the
load average. The eval's CPU is this process's only: with a core free (load below cores - 0.5)
a worker process reads the labels meanwhile.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import resource
import tempfile
import time

from PIL import Image

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.predictions import sgb_input_size

LABELS = ["red container", "orange container", "yellow container", "robot manipulator"]
PREDICATES = ["left of", "right of", "above", "below"]
W, H = 1920, 1080


def build(folder: str, n: int, rels: int, seed: int = 3) -> str:
    images = os.path.join(folder, "images")
    pred_path = os.path.join(folder, "custom_prediction.json")
    if os.path.isfile(pred_path):
        return pred_path
    os.makedirs(images, exist_ok=True)
    rng = random.Random(seed)
    tiny = io.BytesIO()
    Image.new("RGB", (32, 18), (90, 100, 120)).save(tiny, "JPEG")
    iw, ih = sgb_input_size(W, H)
    sx, sy = iw / W, ih / H
    files, pred = [], {}
    for i in range(n):
        name = f"{1650000000000000000 + i * 200_000_000}.jpg"
        with open(os.path.join(images, name), "wb") as f:
            f.write(tiny.getvalue())
        ann = ImageAnnotation(filename=name, width=W, height=H)
        for k, label in enumerate(LABELS):
            x = 100 + 420 * k + rng.randint(-30, 30)
            y = 600 if k < 3 else 100
            ann.add_box(label, (x, y, x + 300, y + (200 if k < 3 else 700)))
        for s in ann.boxes:
            for o in ann.boxes:
                if s != o:
                    a, b = ann.boxes[s], ann.boxes[o]
                    if abs(a.center[0] - b.center[0]) >= abs(a.center[1] - b.center[1]):
                        p = "left of" if a.center[0] < b.center[0] else "right of"
                    else:
                        p = "above" if a.center[1] < b.center[1] else "below"
                    ann.add_relation(s, p, o)
        write_voc(ann, os.path.join(images, name[:-4] + ".xml"))
        boxes = [list(b.rect) for b in ann.boxes.values()]
        labels = [LABELS.index(b.label) + 1 for b in ann.boxes.values()]
        while len(boxes) < 20:
            x, y = rng.randint(0, W - 200), rng.randint(0, H - 200)
            boxes.append([x, y, x + 150, y + 150])
            labels.append(rng.randint(1, 4))
        pairs, all_scores = [], []
        for _ in range(rels):
            s, o = rng.sample(range(len(boxes)), 2)
            v = [rng.random() for _ in range(len(PREDICATES) + 1)]
            total = sum(v)
            pairs.append([s, o])
            all_scores.append([round(x / total, 4) for x in v])
        pred[str(i)] = {
            "bbox": [[round(x1 * sx, 2), round(y1 * sy, 2), round(x2 * sx, 2), round(y2 * sy, 2)]
                     for x1, y1, x2, y2 in boxes],
            "bbox_labels": labels, "bbox_scores": [round(rng.random(), 4) for _ in boxes],
            "rel_pairs": pairs,
            "rel_labels": [max(range(1, 5), key=lambda j, v=v: v[j]) for v in all_scores],
            "rel_scores": [max(v[1:]) for v in all_scores], "rel_all_scores": all_scores}
        files.append(os.path.join(images, name))
    with open(os.path.join(folder, "custom_data_info.json"), "w") as f:
        json.dump({"idx_to_files": files, "ind_to_classes": ["__background__", *LABELS],
                   "ind_to_predicates": ["__background__", *PREDICATES]}, f)
    with open(pred_path + ".tmp", "w") as f:
        json.dump(pred, f)
    os.replace(pred_path + ".tmp", pred_path)
    return pred_path


def bench_cli(folder: str, pred_path: str) -> dict[str, float]:
    from labelimg_rel.cli import main
    from labelimg_rel.dataset import Dataset
    from labelimg_rel.eval_labels import load_eval_batch
    from labelimg_rel.paths import load_label_set
    from labelimg_rel.predictions import gc_paused, load_predictions
    from labelimg_rel.sgg_eval import evaluate

    images = os.path.join(folder, "images")
    t0, c0 = time.perf_counter(), time.process_time()
    with contextlib.redirect_stdout(io.StringIO()) as out:
        code = main(["eval", images, "--predictions", pred_path, "--json"])
    total, cpu = time.perf_counter() - t0, time.process_time() - c0
    result = json.loads(out.getvalue())
    labels = load_label_set()
    dataset = Dataset(images)
    cpu_of: dict[str, float] = {}
    with gc_paused():  # the phases as the command runs them (here one after the other)
        t0, c0 = time.perf_counter(), time.process_time()
        preds = load_predictions(pred_path, dataset.images, labels)
        t1, c1 = time.perf_counter(), time.process_time()
        frames = list(zip(dataset.images, (r for r, _e, _n in load_eval_batch(dataset.images,
                                                                            dataset)),
                          strict=True))
        t2, c2 = time.perf_counter(), time.process_time()
        evaluate(frames, preds, labels.predicates)
        t3, c3 = time.perf_counter(), time.process_time()
        cpu_of = {"read_predictions_cpu_s": round(c1 - c0, 3),
                  "read_labels_cpu_s": round(c2 - c1, 3), "score_cpu_s": round(c3 - c2, 3)}
    return {"eval_s": round(total, 3), "eval_cpu_s": round(cpu, 3), "exit": code,
            "read_predictions_s": round(t1 - t0, 3),
            "read_labels_s": round(t2 - t1, 3), "score_s": round(t3 - t2, 3), **cpu_of,
            "R@50": round(result["all"]["recall_gc"]["@50"], 4),
            "images_scored": result["images"]["evaluated"]}


def bench_dock(folder: str, pred_path: str) -> dict[str, float]:
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PyQt5.QtCore import QSettings
    from PyQt5.QtWidgets import QApplication

    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    settings = tempfile.mkdtemp(prefix="bench_eval_settings_")
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, settings)
    app = QApplication.instance() or QApplication([])
    window = MainWindow(load_label_set())
    window.show()
    window.open_dir(os.path.join(folder, "images"))
    window.files_panel.model.finish_scan()
    app.processEvents()
    t0, c0 = time.perf_counter(), time.process_time()
    ok = window.predictions.load(pred_path)
    app.processEvents()
    took, cpu = time.perf_counter() - t0, time.process_time() - c0
    t0, c0 = time.perf_counter(), time.process_time()
    k0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    window.predictions.ranking.run()  # every labelled frame read and compared, in a worker
    while window.predictions.ranking.busy:
        app.processEvents()
        time.sleep(0.01)
    rank, rank_cpu = time.perf_counter() - t0, time.process_time() - c0  # the window's CPU
    k1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    worker_cpu = (k1.ru_utime + k1.ru_stime) - (k0.ru_utime + k0.ru_stime)
    panel = window.predictions
    panel.rel_slider.setValue(panel.rel_slider.value() + 30)  # a slider moved and settled
    t0 = time.perf_counter()
    panel.ranking.follow_thresholds()
    app.processEvents()
    rerank = time.perf_counter() - t0
    window.doc.mark_saved()
    window.close()
    window.loader.shutdown()
    return {"dock_load_s": round(took, 3), "dock_load_cpu_s": round(cpu, 3),
            "dock_ok": ok, "rank_s": round(rank, 3), "rank_cpu_s": round(rank_cpu, 3),
            "rank_worker_cpu_s": round(worker_cpu, 3), "rerank_after_slider_s": round(rerank, 3)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--images", type=int, default=10_000)
    p.add_argument("--rels", type=int, default=100)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    p.add_argument("--no-gui", action="store_true")
    a = p.parse_args()
    folder = os.path.join(a.dir, f"eval_{a.images}_{a.rels}")
    t0 = time.perf_counter()
    pred_path = build(folder, a.images, a.rels)
    out: dict = {"images": a.images, "rels_per_image": a.rels,
                 "prediction_mb": round(os.path.getsize(pred_path) / 1e6, 1),
                 "build_s": round(time.perf_counter() - t0, 1)}
    out.update(bench_cli(folder, pred_path))
    if not a.no_gui:
        out.update(bench_dock(folder, pred_path))
    out["loadavg_1m"] = round(os.getloadavg()[0], 2)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
