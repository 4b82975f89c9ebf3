"""Space through a sequence with carry-forward, in the real window, offscreen.

python benchmarks/bench_carry_steps.py [--frames 60] [--boxes 4]  (Space must verify: crowded
frames whose plates find no room stop at the first frame, and the script says so)

Frame 0 has ``--boxes`` boxes; every later frame is unlabelled. D onto frame 1 offers frame 0's
boxes; each Space then accepts, verifies and steps on, and the next frame is offered the same
boxes (the carry preview drawn anew each time). Printed as one JSON line: the preview's own
draw (``preview_ms``, CarryPreview.show) and the whole step (``space_ms``: the key and the
events it leaves queued, the new frame's paint included), both main-thread CPU time, medians
and minima, with the load average before and after.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from PyQt5.QtCore import QSettings, Qt
from PyQt5.QtGui import QColor, QImage
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication

T0, PERIOD = 1_650_000_000_000_000_000, 200_000_000  # nanosecond stamps: a sequence
LABELS = ("red container", "orange container", "yellow container", "robot manipulator")


def write_sequence(folder: str, frames: int, boxes: int) -> None:
    from labelimg_rel.formats.voc import write_voc
    from labelimg_rel.model import ImageAnnotation

    image = QImage(1280, 720, QImage.Format.Format_RGB32)
    image.fill(QColor(90, 120, 120))
    for i in range(frames):
        image.save(os.path.join(folder, f"{T0 + i * PERIOD}.png"))
    first = ImageAnnotation(filename=f"{T0}.png", width=1280, height=720, verified=True)
    for k in range(boxes):  # spread out: every plate finds room, so Space verifies and steps
        x = 40 + (k % 4) * 320
        y = 60 + (k // 4) * 240
        first.add_box(LABELS[k % len(LABELS)], (x, y, x + 80, y + 60))
    write_voc(first, os.path.join(folder, f"{T0}.xml"))


def settle(app: QApplication) -> None:
    for _ in range(5):
        app.processEvents()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--frames", type=int, default=60)
    p.add_argument("--boxes", type=int, default=4)
    args = p.parse_args()
    load_before = os.getloadavg()[0]
    app = QApplication([])
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    folder = tempfile.mkdtemp(prefix="carry-")
    write_sequence(folder, args.frames, args.boxes)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tempfile.mkdtemp())
    window = MainWindow(load_label_set())
    window.resize(1350, 720)
    window.show()
    window.open_dir(folder, folder)
    window.files_panel.model.finish_scan()
    settle(app)
    preview, shows = window.carry.preview, []
    show = preview.show

    def timed_show(*a: object) -> None:
        start = time.thread_time()
        show(*a)  # type: ignore[arg-type]
        shows.append((time.thread_time() - start) * 1000)

    preview.show = timed_show  # type: ignore[method-assign]
    port = window.view.viewport()
    QTest.keyClick(port, Qt.Key_D)
    steps = []
    for _ in range(args.frames - 2):
        settle(app)
        start = time.thread_time()
        QTest.keyClick(port, Qt.Key_Space)
        settle(app)
        steps.append((time.thread_time() - start) * 1000)
    if len(shows) < 2:
        sys.exit("Space did not step (a carried box or plate was not on screen): try fewer "
                 "--boxes")
    verified = sum(1 for name in os.listdir(folder) if name.endswith(".xml"))
    print(json.dumps({
        "load_avg_1m_before": load_before, "frames": args.frames, "boxes": args.boxes,
        "offers": len(shows), "files_written": verified,
        "preview_ms": round(statistics.median(shows), 2),
        "preview_min_ms": round(min(shows), 2),
        "space_ms": round(statistics.median(steps), 1), "space_min_ms": round(min(steps), 1),
        "load_avg_1m_after": os.getloadavg()[0]}))
    window.close()


if __name__ == "__main__":
    main()
