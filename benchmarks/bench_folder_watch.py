"""How fast the window follows label files another process writes; prints one JSON line.

python benchmarks/bench_folder_watch.py [--files N] [--writes K]

A folder of N images, half with a VOC file; the real main window (offscreen) is open on it. A
separate process then writes K label files one at a time (atomically, as our writers and most
tools do) and, after each, the time until the file list shows the new counts is measured
(``follow_ms``: median and worst), as is the time until an in-place rewrite (LabelImg's way; seen
by the periodic re-stat, not by a directory event) shows (``inplace_ms``). ``scan_ms`` is one
re-stat of the folder's label files (it runs in a thread). The load average is printed too:
the figures mean little without it.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
HERE = os.path.dirname(os.path.abspath(__file__))
WRITER = os.path.join(os.path.dirname(HERE), "tests", "outside_writer.py")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--files", type=int, default=2000)
    parser.add_argument("--writes", type=int, default=10)
    args = parser.parse_args()
    from PIL import Image
    from PyQt5.QtCore import QSettings
    from PyQt5.QtWidgets import QApplication

    tmp = tempfile.mkdtemp(prefix="bench_watch_")
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, os.path.join(tmp, "settings"))
    app = QApplication(sys.argv)
    sys.path.insert(0, os.path.dirname(WRITER))
    from outside_writer import annotation

    from labelimg_rel.formats.voc import write_voc
    from labelimg_rel.gui.folder_watch import annotation_snapshot
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    folder = os.path.join(tmp, "img")
    os.makedirs(folder)
    Image.new("RGB", (320, 240), (90, 120, 150)).save(os.path.join(folder, "f00000.png"))
    names = [f"f{i:05d}.png" for i in range(args.files)]
    for i, name in enumerate(names[1:], 1):
        os.link(os.path.join(folder, names[0]), os.path.join(folder, name))
        if i % 2:
            write_voc(annotation(name, 320, 240, 1, 0), os.path.join(folder, f"f{i:05d}.xml"))
    window = MainWindow(load_label_set())
    window.show()
    window.open_dir(folder)
    window.files_panel.model.finish_scan()
    model = window.files_panel.model

    def wait_for(name: str, boxes: int) -> float:
        start = time.perf_counter()
        while (model.infos.get(name) is None or model.infos[name].boxes != boxes) \
                and time.perf_counter() - start < 10:
            app.processEvents()
            time.sleep(0.002)
        return (time.perf_counter() - start) * 1000

    def outside(verb: str, name: str, boxes: int) -> None:
        path = os.path.join(folder, name.replace(".png", ".xml"))
        subprocess.run([sys.executable, WRITER, verb, path, name, "320", "240", str(boxes), "0"],
                       check=True)

    follow, inplace = [], []
    for k in range(args.writes):
        name = names[2 + 2 * k]  # unlabelled frames, away from the open one
        outside("write", name, 3)
        follow.append(wait_for(name, 3))
        outside("inplace", name, 2)
        inplace.append(wait_for(name, 2))
    start = time.perf_counter()
    annotation_snapshot([folder])
    scan_ms = (time.perf_counter() - start) * 1000
    window.close()
    print(json.dumps({
        "files": args.files, "writes": args.writes,
        "follow_ms": {"median": round(statistics.median(follow)), "max": round(max(follow))},
        "inplace_ms": {"median": round(statistics.median(inplace)),
                       "max": round(max(inplace))},
        "scan_ms": round(scan_ms, 1), "loadavg": [round(x, 2) for x in os.getloadavg()]}))


if __name__ == "__main__":
    main()
