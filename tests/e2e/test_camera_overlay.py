"""With the folder's camera.json and poses, the window marks the projected end effector on each
frame and G places the robot there: the demo's boxes-only frames get their true relations."""

import os

import numpy as np
import pytest
from PyQt5.QtCore import Qt

from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera
from labelimg_rel.formats.voc import read_voc
from tests.gui_helpers import key


def test_marker_sits_on_the_drawn_end_effector(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.interpolate.setChecked(True)
    assert window.camera.path == demo_data["camera"]  # found beside images/ and labels/
    name = window.current
    t = (int(name.split(".")[0]) - START_NS) / 1e9
    want = demo_camera(480, 270).project(np.array([_effector_xyz(t)]))[0]
    assert window.camera.marker.isVisible()
    pos = window.camera.marker.pos()
    assert (pos.x(), pos.y()) == pytest.approx(tuple(want), abs=0.5)
    assert any("end effector at" in line for line in window.view.overlay_lines)


def test_g_uses_the_end_effector(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.interpolate.setChecked(True)
    labels = demo_data["labels"]
    boxes_only = [n for n in sorted(os.listdir(labels)) if n.endswith(".xml")
                  and not read_voc(os.path.join(labels, n)).relations]
    for xml in boxes_only:
        window.open_image(xml[:-4] + ".jpg")
        key(window, Qt.Key_G)
        key(window, Qt.Key_Return)
        truth = read_voc(os.path.join(demo_data["truth"], xml))
        assert {r.key for r in window.doc.ann.relations.values()} == \
            {r.key for r in truth.relations.values()}


def test_no_camera_no_marker(make_window, demo_data, tmp_path):
    os.remove(demo_data["camera"])
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    assert window.camera.camera is None and not window.camera.marker.isVisible()
