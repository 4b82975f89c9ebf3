"""Dense-frame edits in the real window, offscreen: G, Enter, undo, redo, deleting a box.

python benchmarks/bench_dense_edits.py [--boxes 10 30] [--repeat 5] [--layouts predicates matrix]
                                       [--profile EDIT] [--paint-only]

One 1920x1080 frame with N boxes and no relations. Each round: G (suggest every pair), Enter
(accept all N*(N-1)), Ctrl+Z and Ctrl+Shift+Z of that step, Del on a box holding 2*(N-1)
relations and Ctrl+Z of the delete; then the frame goes back to no relations for the next
round. Each edit is timed twice: ``key_ms``, from the key until the key's handler returns
(when the next key could be read), and ``frame_ms``, until the canvas has painted the result
(deferred work that runs before that paint is counted in it); the window is left idle before
the next key. Each size runs twice: with the Predicates tab in front of the relation matrix (as
the window starts) and with the matrix in front (``matrix``: it is drawn and fitted too).
``*_cpu_ms`` are the same spans in the main thread's CPU time (on a shared, loaded machine
closer to what an idle one would take than the wall time). Medians (and minima) over --repeat
rounds, one JSON line, with the load average before and after.

--profile EDIT (g, enter, undo, redo, delete, undo_delete) prints the cProfile of that edit
(key until frame painted, at the first --boxes size) to stderr, sorted by cumulative time.

``paint``: the canvas repainted whole (``viewport().grab()``, median of 10) on bench_gui's heavy
frame (300 boxes, 3,000 arrows: the dense drawing), on 4 boxes with 12 relations (plates,
halos and leaders), and on 30 boxes just after G (870 pending suggestions); each also as
``*_redraw_ms``, the arrow layer drawing anew (not from its device cache). --profile paint
prints the heavy frame's profile; --paint-only skips the edits.
"""

from __future__ import annotations

import argparse
import cProfile
import json
import os
import pstats
import statistics
import sys
import tempfile
import time
from collections.abc import Callable

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from gui_dense import write_frame  # the same dense frame bench_gui measures
from PyQt5.QtCore import QCoreApplication, QEvent, QEventLoop, QObject, QSettings, Qt, QTimer
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QWidget

EDITS = ("g", "enter", "undo", "redo", "delete", "undo_delete")
PAINTS = 10


class PaintProbe(QObject):
    """True once ``widget`` got a Paint event after ``arm()``."""

    def __init__(self, widget: QWidget) -> None:
        super().__init__(widget)
        self.armed = self.seen = False
        widget.installEventFilter(self)

    def arm(self) -> None:
        self.armed, self.seen = True, False

    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt's name
        if self.armed and event.type() == QEvent.Paint:
            self.seen = True
        return False


def run_until(done: Callable[[], bool], timeout: float = 120.0) -> float:
    """Run the event loop (blocking between events, as an application does) until ``done``."""
    start = time.perf_counter()
    guard = QTimer()
    guard.start(20)
    while not done():
        if time.perf_counter() - start > timeout:
            raise TimeoutError
        QCoreApplication.processEvents(QEventLoop.AllEvents | QEventLoop.WaitForMoreEvents)
    return time.perf_counter()


def settle(app: QApplication) -> None:
    """Let the window go idle: three rounds of 60 ms of event loop (timers started by what the
    round before ran get their turn)."""
    quiet = [False]
    for _ in range(3):
        quiet[0] = False
        QTimer.singleShot(60, lambda: quiet.__setitem__(0, True))
        run_until(lambda: quiet[0])


def dense_window(app: QApplication, n: int):  # noqa: ANN201 - a MainWindow
    """A fresh window (fresh settings: the one before saved its dock layout, matrix in front)
    on a new folder holding one frame of ``n`` boxes, fitted and settled."""
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    folder = tempfile.mkdtemp(prefix=f"dense{n}-")
    write_frame(folder, n)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tempfile.mkdtemp())
    window = MainWindow(load_label_set())
    window.acts.autosave.setChecked(False)
    window.resize(1350, 720)
    window.show()
    window.open_dir(folder, folder)
    window.files_panel.model.finish_scan()
    window.view.fit_window()
    settle(app)
    return window


def measure(n: int, repeat: int, profile: str | None, app: QApplication,
            matrix: bool = False) -> dict[str, object]:
    window = dense_window(app, n)
    probe = PaintProbe(window.view.viewport())
    view = window.view
    if matrix:
        window.acts.matrix.trigger()  # what Ctrl+M does: the matrix tab in front
    settle(app)
    timings: dict[str, dict[str, list[float]]] = {
        e: {"key_ms": [], "frame_ms": [], "key_cpu_ms": [], "frame_cpu_ms": []} for e in EDITS}

    def send(edit: str, first: bool, keys: Callable[[], None]) -> None:
        for _ in range(400):
            if QApplication.activeWindow() is window:
                break
            window.activateWindow()
            QTest.qWait(5)
        view.setFocus()
        settle(app)
        prof = cProfile.Profile() if edit == profile and first else None
        probe.arm()
        c0, t0 = time.thread_time(), time.perf_counter()
        if prof is not None:
            prof.enable()
        keys()
        c1, t1 = time.thread_time(), time.perf_counter()
        window.view.viewport().update()  # an edit that repaints nothing still ends in a frame
        t2 = run_until(lambda: probe.seen)
        c2 = time.thread_time()
        if prof is not None:
            prof.disable()
            pstats.Stats(prof, stream=sys.stderr).sort_stats("cumulative").print_stats(45)
        probe.armed = False
        timings[edit]["key_ms"].append((t1 - t0) * 1e3)
        timings[edit]["frame_ms"].append((t2 - t0) * 1e3)
        timings[edit]["key_cpu_ms"].append((c1 - c0) * 1e3)
        timings[edit]["frame_cpu_ms"].append((c2 - c0) * 1e3)

    ann = window.doc.ann
    relations = []
    for r in range(repeat):
        first = r == 0  # only the first round is profiled
        send("g", first, lambda: QTest.keyClick(view, Qt.Key_G))
        send("enter", first, lambda: QTest.keyClick(view, Qt.Key_Return))
        relations.append(len(window.doc.ann.relations))
        send("undo", first, lambda: QTest.keyClick(view, Qt.Key_Z, Qt.ControlModifier))
        send("redo", first, lambda: QTest.keyClick(view, Qt.Key_Z,
                                                   Qt.ControlModifier | Qt.ShiftModifier))
        ann = window.doc.ann
        victim = min(ann.boxes)
        window.scene.select_only([victim])
        send("delete", first, lambda: QTest.keyClick(view, Qt.Key_Delete))
        send("undo_delete", first, lambda: QTest.keyClick(view, Qt.Key_Z, Qt.ControlModifier))
        window.scene.select_only([])
        window.doc.undo_stack.setIndex(0)  # back to no relations for the next round
        settle(app)
    out: dict[str, object] = {"boxes": n, "relations": relations[0] if relations else 0}
    for edit, figures in timings.items():
        out[edit] = {k: round(statistics.median(v), 1) for k, v in figures.items() if v}
        out[edit].update({k.replace("_ms", "_min_ms"): round(min(v), 1)
                          for k, v in figures.items() if v})
    window.doc.mark_saved()
    window.close()
    app.processEvents()
    return out


def _grab_ms(window, prof: cProfile.Profile | None = None, redraw: bool = False  # noqa: ANN001
             ) -> float:
    """Median ms of a whole-canvas repaint (what an expose or a hover elsewhere costs); with
    ``redraw`` the arrow layer draws its arrows and plates anew each time (what a restyle,
    e.g. a focused box, costs beside its rebuild), not from its device cache."""
    port = window.view.viewport()
    port.grab()  # the first paint after a change lays out and rebuilds the caches: not timed
    times = []
    for _ in range(PAINTS):
        if redraw:
            window.scene.arrow_layer.update()
        if prof is not None:
            prof.enable()
        t = time.perf_counter()
        port.grab()
        times.append((time.perf_counter() - t) * 1e3)
        if prof is not None:
            prof.disable()
    return round(statistics.median(times), 1)


def measure_paint(app: QApplication, profile: bool) -> dict[str, float]:
    """paint_ms of the three frames named in the module docstring."""
    from bench_gui import heavy_annotation  # the frame bench_gui's paint_ms draws

    from labelimg_rel.model import ImageAnnotation
    from labelimg_rel.spatial import all_pair_relations

    window = dense_window(app, 30)
    out: dict[str, float] = {}
    QTest.keyClick(window.view, Qt.Key_G)
    settle(app)
    out["suggested_30_boxes_870_ms"] = _grab_ms(window)
    out["suggested_30_boxes_870_redraw_ms"] = _grab_ms(window, redraw=True)
    window.suggestions.clear()
    light = ImageAnnotation(filename="dense.png", width=1920, height=1080)
    for k in range(4):
        x = 150 + 430 * k
        light.add_box("red container", (x, 300 + 80 * k, x + 260, 560 + 80 * k))
    for s, p, o in all_pair_relations(list(light.boxes.values())):
        light.add_relation(s, p, o)
    window.doc.load(light, "dense.png", None)
    settle(app)
    out["boxes_4_relations_12_ms"] = _grab_ms(window)
    out["boxes_4_relations_12_redraw_ms"] = _grab_ms(window, redraw=True)
    window.doc.load(heavy_annotation(), "dense.png", None)
    settle(app)
    prof = cProfile.Profile() if profile else None
    out["boxes_300_arrows_3000_ms"] = _grab_ms(window, prof)
    out["boxes_300_arrows_3000_redraw_ms"] = _grab_ms(window, redraw=True)
    if prof is not None:
        pstats.Stats(prof, stream=sys.stderr).sort_stats("tottime").print_stats(30)
    window.doc.mark_saved()
    window.close()
    app.processEvents()
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--boxes", type=int, nargs="+", default=[10, 30])
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--profile", choices=(*EDITS, "paint"))
    p.add_argument("--paint-only", action="store_true", help="only the paint figures")
    p.add_argument("--layouts", nargs="+", choices=("predicates", "matrix"),
                   default=["predicates", "matrix"],
                   help="which tab is in front of the other: the Predicates one (the window's "
                        "start) and/or the relation matrix")
    a = p.parse_args()
    app = QApplication(sys.argv[:1])
    result: dict[str, object] = {"load_avg_1m_before": round(os.getloadavg()[0], 2),
                                 "repeat": a.repeat}
    result["paint"] = measure_paint(app, a.profile == "paint")
    for i, n in enumerate([] if a.paint_only else a.boxes):
        if "predicates" in a.layouts:
            result[f"boxes_{n}"] = measure(n, a.repeat, a.profile if i == 0 else None, app)
        if "matrix" in a.layouts:  # profiled when it is the only layout
            first = i == 0 and "predicates" not in a.layouts
            result[f"boxes_{n}_matrix"] = measure(n, a.repeat, a.profile if first else None, app,
                                                  matrix=True)
    result["load_avg_1m_after"] = round(os.getloadavg()[0], 2)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
