"""File → Export Visual Genome… from the window: writes the folder, or nothing when cancelled."""

import json
import os

from PyQt5.QtCore import QTimer
from PyQt5.QtWidgets import QProgressDialog

from labelimg_rel.export import ExportOptions
from tests.gui_helpers import export_from_menu


def test_export_from_the_menu_writes_vg_with_robot_positions(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    out = tmp_path / "vg"
    export_from_menu(window, out, sgg=True)
    data = json.loads((out / "image_data.json").read_text())
    assert len(data) == 5 and all(d["robot_position"] for d in data)
    assert (out / "VG-SGG-with-attri.h5").exists()
    assert window.last_export.relations == 48


def test_cancelled_export_leaves_no_folder(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    out = tmp_path / "vg"
    QTimer.singleShot(0, lambda: [d.cancel() for d in window.findChildren(QProgressDialog)])
    window.export_to(str(out), ExportOptions())
    assert not out.exists()
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".vg")]
    assert "cancelled" in window.statusBar().currentMessage()
