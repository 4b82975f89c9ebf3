"""The Calibration dock as an annotator uses it: the Clicks list shows "outlier" in full, every
click leaves a marker on the canvas (its own frame only), frames already clicked are ticked in
the Suggested list, and the status bar names the camera file in use."""

import os

import numpy as np
from gui_helpers import click, key
from PyQt5.QtCore import Qt

from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera, write_demo


def truth_px(name: str) -> tuple[float, float]:
    t = (int(name.split(".")[0]) - START_NS) / 1e9
    u, v = demo_camera(480, 270).project(np.array([_effector_xyz(t)]))[0]
    return float(u), float(v)


def _calibrating(make_window, tmp_path):
    demo = write_demo(str(tmp_path / "d"), n=40, width=480, height=270)
    os.remove(demo["camera"])
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.acts.calibrate.trigger()
    return window, window.calibration, demo


def test_clicks_list_shows_outlier_in_full(make_window, tmp_path):
    window, panel, _ = _calibrating(make_window, tmp_path)
    frames = [panel.suggested.item(i).text() for i in range(panel.suggested.count())]
    for k, name in enumerate(frames):
        window.open_image(name)
        u, v = truth_px(name)
        click(window, u + (40 if k == 3 else 0), v)
    assert not panel.result.inliers[3]
    item = panel.points.item(3)
    width = panel.points.viewport().width()
    shown = panel.points.fontMetrics().elidedText(item.text(), Qt.ElideRight, width - 8)
    assert "outlier" in shown, (shown, width)
    assert item.data(Qt.UserRole) == frames[3] and frames[3] in item.toolTip()


def test_a_calibration_click_leaves_a_marker_on_its_frame(make_window, tmp_path):
    window, panel, _ = _calibrating(make_window, tmp_path)
    first, second = window.dataset.images[0], window.dataset.images[1]
    window.open_image(first)
    u, v = truth_px(first)
    click(window, u, v)
    marker = panel.click_marker
    assert marker.scene() is window.scene and marker.isVisible()
    assert abs(marker.pos().x() - u) < 1.5 and abs(marker.pos().y() - v) < 1.5
    key(window, Qt.Key_D)
    assert window.current == second and not marker.isVisible()  # no click on this frame
    key(window, Qt.Key_A)
    assert window.current == first and marker.isVisible()
    window.acts.calibrate.trigger()  # calibration off: the marker goes
    assert not marker.isVisible()


def test_clicked_frames_are_ticked_in_the_suggested_list(make_window, tmp_path):
    window, panel, _ = _calibrating(make_window, tmp_path)
    items = [panel.suggested.item(i) for i in range(panel.suggested.count())]
    assert all(item.checkState() == Qt.Unchecked for item in items)
    window.open_image(items[2].text())
    click(window, *truth_px(items[2].text()))
    states = [item.checkState() for item in items]
    assert states[2] == Qt.Checked and states.count(Qt.Checked) == 1


def test_status_bar_names_the_camera_file_in_use(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.camera.path is not None
    label = window.session.label
    assert "Camera: camera.json" in label.text()
    assert window.camera.path in label.toolTip()
