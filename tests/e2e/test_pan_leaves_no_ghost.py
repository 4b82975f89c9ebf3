"""Middle-drag pan repaints the corner info box in its corner and nowhere else."""

import numpy as np
from gui_helpers import on_screen, pan
from PyQt5.QtCore import QPoint


def test_middle_drag_pan_leaves_no_ghost_of_the_info_box(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])  # the info box shows the frame's pose
    window.loader.settle()
    assert len(window.view.overlay_lines) >= 2
    window.view.zoom_by(3.0)  # room to pan
    vp = window.view.viewport()
    on_screen(vp)
    for delta in (QPoint(-36, -24), QPoint(30, 18)):  # box shifted within reach of its corner
        pan(window, QPoint(vp.width() // 2, vp.height() // 2), delta)
        shown = on_screen(vp)
        vp.repaint()  # what a full repaint of the same view shows
        truth = on_screen(vp)
        differs = np.abs(shown.astype(int) - truth.astype(int)).max(axis=2) > 24
        assert differs.sum() == 0, f"{differs.sum()} pixels stale after a pan by {delta}"
