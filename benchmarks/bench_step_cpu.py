"""GUI-thread CPU of a D onto a prefetched frame, key to first paint; print one JSON line.

python benchmarks/bench_step_cpu.py [--images N] [--keys K] [--profile [N]]

The wall time of a switch on a shared two-core machine is mostly waiting for a core; the GUI
thread's own CPU time (``time.thread_time``) from the key press to the end of the first paint
of the new frame is what this code spends, and what the issue's 8 ms goal is about. Each D
waits until the neighbours are decoded (the loader settled), so every key finds its frame
prefetched. The folder is bench_gui's synthetic one (4 boxes / 12 relations on two thirds of
the frames). ``--profile`` prints the cProfile of the keys (cumulative, top N lines).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import os
import pstats
import statistics
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from bench_gui import (
    HOLD_HZ,
    PaintProbe,
    ensure_active,
    generate,
    hold_key,
    let_go,
    loadavg,
    queue_key,
    until_painted,
    warm_page_cache,
)
from PyQt5.QtCore import QCoreApplication, QSettings
from PyQt5.QtWidgets import QApplication


def measure(images: str, labels: str, keys: int, profile: int, hold: int = 0
            ) -> dict[str, object]:
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    window = MainWindow(load_label_set())
    window.resize(1600, 1000)
    window.show()
    QCoreApplication.processEvents()
    probe = PaintProbe(window.view.viewport())
    window.image_shown.connect(lambda _name: probe.arm())
    window.open_dir(images, labels)
    until_painted(probe)
    scan = window.files_panel.model.scan_complete
    while not scan():  # the folder's status scan is not a switch's cost (bench_gui waits too)
        QCoreApplication.processEvents()
        time.sleep(0.001)
    window.loader.settle()
    window.view.setFocus()
    prof = cProfile.Profile(time.thread_time) if profile else None  # CPU, not waits
    cpu, wall = [], []
    for _ in range(keys):
        window.loader.settle()  # the neighbours are decoded: this D finds its frame ready
        QCoreApplication.processEvents()
        probe.disarm()
        c0, t0 = time.thread_time(), time.perf_counter()
        if prof is not None:
            prof.enable()
        queue_key(window.view, False)
        queue_key(window.view, False, release=True)
        t1 = until_painted(probe)
        if prof is not None:
            prof.disable()
        cpu.append((time.thread_time() - c0) * 1e3)
        wall.append((t1 - t0) * 1e3)
    out: dict[str, object] = {
        "keys": keys, "cpu_median_ms": round(statistics.median(cpu), 2),
        "cpu_min_ms": round(min(cpu), 2), "wall_median_ms": round(statistics.median(wall), 2)}
    if prof is not None:
        buf = io.StringIO()
        stats = pstats.Stats(prof, stream=buf).sort_stats("cumulative")
        stats.print_stats(profile)
        if os.environ.get("BENCH_CALLEES"):  # e.g. BENCH_CALLEES="show|rebuild"
            stats.print_callees(os.environ["BENCH_CALLEES"])
        out["profile"] = buf.getvalue()
    if hold:
        out["held"] = _held(window, probe, hold)
    window.doc.mark_saved()
    window.close()
    QCoreApplication.processEvents()
    return out


def _held(window, probe: PaintProbe, keys: int) -> dict[str, object]:  # noqa: ANN001
    """D held at HOLD_HZ from the first image (as bench_gui's held_key): latency per key and
    the GUI thread's and the whole process's CPU per key."""
    names = window.dataset.images
    window.open_image(names[0])
    window.loader.settle()
    QCoreApplication.processEvents()
    ensure_active(window)
    window.view.setFocus()
    key_of = {name: k for k, name in enumerate(names[1:])}
    window.image_shown.connect(lambda name: probe.arm(key_of.get(name)))
    c0, p0 = time.thread_time(), time.process_time()
    held = hold_key(lambda k, repeat: queue_key(window.view, repeat), probe,
                    min(keys, len(names) - 1))
    c1, p1 = time.thread_time(), time.process_time()
    let_go(window.view)
    window.loader.settle()
    n = max(1, int(held["keys"]))
    return {**held, "gui_cpu_per_key_ms": round((c1 - c0) / n * 1e3, 2),
            "process_cpu_per_key_ms": round((p1 - p0) / n * 1e3, 2)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--images", type=int, default=2_000)
    p.add_argument("--keys", type=int, default=40)
    p.add_argument("--profile", type=int, nargs="?", const=45, default=0,
                   help="print the cProfile of the keys (top N, default 45)")
    p.add_argument("--hold-seconds", type=float, default=0.0,
                   help="then hold D at 30 Hz this long (latency and CPU per key)")
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    images, labels = generate(os.path.join(a.dir, f"gui_{a.images}"), a.images, "synthetic")
    warm_page_cache(images)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tempfile.mkdtemp())
    app = QApplication(sys.argv[:1])
    result: dict[str, object] = {"images": a.images, "loadavg": loadavg()}
    result.update(measure(images, labels, a.keys, a.profile, round(a.hold_seconds * HOLD_HZ)))
    result["loadavg_end"] = loadavg()
    text = result.pop("profile", None)
    print(json.dumps(result))
    if text:
        print(text)
    del app


if __name__ == "__main__":
    main()
