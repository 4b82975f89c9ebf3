"""Calibrating in the window with clicks: the end effector clicked in the suggested frames gives
a camera.json that reprojects the demo's end effector within a pixel; a wrong click is flagged
and can be removed; frames without a pose take no click."""

import json
import os

import numpy as np
from PyQt5.QtCore import Qt

from labelimg_rel.camera_io import load_camera
from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera, write_demo
from tests.gui_helpers import click


def truth_px(name: str) -> tuple[float, float]:
    t = (int(name.split(".")[0]) - START_NS) / 1e9
    u, v = demo_camera(480, 270).project(np.array([_effector_xyz(t)]))[0]
    return float(u), float(v)


def test_clicks_in_suggested_frames_give_the_camera(make_window, tmp_path):
    demo = write_demo(str(tmp_path / "d"), n=40, width=480, height=270)
    os.remove(demo["camera"])  # calibrate from scratch
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.acts.calibrate.trigger()
    panel = window.calibration
    frames = [panel.suggested.item(i).text() for i in range(panel.suggested.count())]
    assert len(frames) == 8 and len(set(frames)) == 8
    for k, name in enumerate(frames):
        window.open_image(name)
        u, v = truth_px(name)
        click(window, u + (40 if k == 3 else 0), v)  # one wrong click, 40 px off
    assert panel.result is not None and panel.result.rms_px < 1.0
    assert not panel.result.inliers[3] and "outlier" in panel.points.item(3).text()
    panel.points.item(3).setSelected(True)
    panel.remove_selected()
    assert len(panel.clicks) == 7 and panel.result.inliers.all()
    path = panel.save()
    assert path == os.path.join(demo["labels"], "camera.json")
    saved = load_camera(path)
    for name in window.dataset.images[::5]:
        t = (int(name.split(".")[0]) - START_NS) / 1e9
        got = saved.project(np.array([_effector_xyz(t)]))[0]
        assert np.hypot(*(got - np.array(truth_px(name)))) < 1.0
    assert json.loads(open(path).read())["calibration"]["points"] == 7
    assert window.camera.path == path  # in use at once: the marker shows
    window.acts.calibrate.trigger()  # off: clicks select again
    assert not window.view.viewport().testAttribute(Qt.WA_SetCursor)


def test_the_clock_offset_is_estimated_from_the_clicks_and_applied(make_window, tmp_path):
    demo = write_demo(str(tmp_path / "d"), n=40, width=480, height=270)
    lines = open(demo["poses"]).read().splitlines()
    shifted = [lines[0]]
    for row in lines[1:]:  # the pose clock runs 40 ms ahead of the camera's
        cells = row.split(",")
        cells[2] = str(int(cells[2]) + 40_000_000)
        shifted.append(",".join(cells))
    open(demo["poses"], "w").write("\n".join(shifted) + "\n")
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.acts.calibrate.trigger()
    panel = window.calibration
    for name in window.dataset.images[::3]:  # 14 clicks along the sweep
        window.open_image(name)
        click(window, *truth_px(name))
    found = panel.estimate_offset()
    assert abs(found - 40.0) < 10.0  # within one pose period
    assert abs(window.pose_panel.offset.value() - found) < 1e-6
    assert panel.result is not None and panel.result.rms_px < 1.0


def test_an_existing_camera_json_is_replaced_only_when_the_user_agrees(make_window, tmp_path):
    from PyQt5.QtWidgets import QMessageBox

    from tests.gui_helpers import Answers

    demo = write_demo(str(tmp_path / "d"), n=40, width=480, height=270)
    os.remove(demo["camera"])
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.acts.calibrate.trigger()
    panel = window.calibration
    for i in range(panel.suggested.count()):
        name = panel.suggested.item(i).text()
        window.open_image(name)
        click(window, *truth_px(name))
    existing = os.path.join(demo["labels"], "camera.json")
    with open(existing, "w") as fh:
        fh.write('{"mine": true}\n')
    answers = Answers(QMessageBox.No)
    assert panel.save() is None and answers.done
    assert open(existing).read() == '{"mine": true}\n'  # byte-identical
    answers = Answers(QMessageBox.Yes)
    assert panel.save() == existing and answers.done
    assert load_camera(existing).image_size == (480, 270)
