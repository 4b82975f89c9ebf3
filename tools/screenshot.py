"""The README screenshots, taken from the real window on the demo data at a laptop's size.

python tools/screenshot.py resources/      (run under xvfb-run, or QT_QPA_PLATFORM=offscreen)

Writes screenshot.png (a demo frame), screenshot_matrix.png (the relation matrix on the
mislabelled frame), screenshot_focus.png (a selected box's relations) and
screenshot_10boxes.png (a 10-box frame with all 90 relations) and screenshot_calibration.png
(calibrating by clicks, the projected end effector shown).
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

from PIL import Image
from PyQt5.QtCore import QSettings
from PyQt5.QtWidgets import QApplication

SIZE = (1350, 720)  # what the window takes on a 1366x768 screen


def _ten_boxes(folder: str) -> str:
    from labelimg_rel.formats.voc import write_voc
    from labelimg_rel.model import ImageAnnotation
    from labelimg_rel.spatial import all_pair_relations

    os.makedirs(folder)
    Image.new("RGB", (1920, 1080), (150, 110, 75)).save(os.path.join(folder, "ten.jpg"))
    ann = ImageAnnotation(filename="ten.jpg", width=1920, height=1080)
    labels = ("red container", "orange container", "yellow container", "robot manipulator")
    for k in range(10):
        x, y = 120 + (k % 4) * 440 + (k // 4) * 150, 100 + (k // 4) * 330
        ann.add_box(labels[k % 4], (x, y, x + 220, y + 190))
    for s, p, o in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(s, p, o)
    write_voc(ann, os.path.join(folder, "ten.xml"))
    return folder


def _calibration(window, folder: str, shot) -> None:  # noqa: ANN001 - window, callable
    """Seven end-effector clicks on a fresh demo without a camera, then the saved camera."""
    import numpy as np

    from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera, write_demo

    demo = write_demo(folder, n=40)
    os.remove(demo["camera"])
    window.open_dir(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.acts.calibrate.trigger()
    panel, camera = window.calibration, demo_camera(1920, 1080)
    for i in range(min(7, panel.suggested.count())):
        name = panel.suggested.item(i).text()
        t = (int(name.split(".")[0]) - START_NS) / 1e9
        u, v = camera.project(np.array([_effector_xyz(t)]))[0]
        window.open_image(name)
        panel.add_click(name, float(u), float(v))
    panel.save()
    shot("screenshot_calibration.png")


def main(out_dir: str) -> None:
    tmp = tempfile.mkdtemp()
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, tmp)
    app = QApplication(sys.argv[:1])
    from labelimg_rel.demo import MISLABELLED_FRAME, write_demo
    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    paths = write_demo(os.path.join(tmp, "demo"), n=12)
    window = MainWindow(load_label_set())
    window.resize(*SIZE)
    window.show()

    def settle() -> None:
        window.files_panel.model.finish_scan()
        window.loader.settle()
        app.processEvents()
        window.view.fit_window()
        deadline = time.monotonic() + 0.4  # the docks repaint shortly after the canvas
        while time.monotonic() < deadline:
            app.processEvents()
            time.sleep(0.01)

    def shot(name: str) -> None:
        settle()
        window.grab().save(os.path.join(out_dir, name))

    window.open_dir(paths["images"], paths["labels"])
    window.load_poses(paths["poses"])
    shot("screenshot.png")
    window.open_image(window.dataset.images[MISLABELLED_FRAME])
    window.acts.matrix.trigger()
    shot("screenshot_matrix.png")
    window.open_image(window.dataset.images[0])
    window.scene.select_only([2])
    shot("screenshot_focus.png")
    window.open_dir(_ten_boxes(os.path.join(tmp, "ten")))
    shot("screenshot_10boxes.png")
    _calibration(window, os.path.join(tmp, "cal"), shot)
    window.close()
    window.deleteLater()
    app.processEvents()


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "resources")
