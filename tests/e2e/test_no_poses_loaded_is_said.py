"""With ``--poses BAG`` and no ``[ros]`` extra, the canvas corner says that no poses are loaded
and why, not "no pose within tolerance" (which means a loaded track missed this image)."""

import sys

from PyQt5.QtWidgets import QApplication, QMessageBox

from labelimg_rel.gui.app import create_window

ROSBAGS = ("rosbags", "rosbags.highlevel", "rosbags.rosbag2", "rosbags.serde",
           "rosbags.typesys")


def test_poses_bag_without_the_ros_extra_says_no_poses_are_loaded(demo_data, tmp_path,
                                                                   monkeypatch, qtbot,
                                                                   isolated_settings):
    for name in ROSBAGS:  # as where the extra is not installed: importing it fails
        monkeypatch.setitem(sys.modules, name, None)
    bag = tmp_path / "run.bag"
    bag.write_bytes(b"#ROSBAG V2.0\n")
    window = create_window(demo_data["images"], save_dir=demo_data["labels"],
                           poses_file=str(bag))
    qtbot.addWidget(window)
    try:
        window.show()
        assert window.pose_panel.track is None
        text = "\n".join(window.view.overlay_lines)
        assert "no pose within tolerance" not in text
        assert "no poses loaded" in text and "labelimg-rel[ros]" in text, text
        assert "no poses loaded" in window.pose_panel.values["source"].text()
    finally:
        for box in QApplication.topLevelWidgets():
            if isinstance(box, QMessageBox):
                box.close()
        window.close()
        window.loader.shutdown()


def test_a_pose_file_that_loads_drops_the_reason(demo_data, make_window, tmp_path,
                                                 monkeypatch):
    for name in ROSBAGS:
        monkeypatch.setitem(sys.modules, name, None)
    window = make_window(demo_data["images"], demo_data["labels"])
    bag = tmp_path / "run.bag"
    bag.write_bytes(b"#ROSBAG V2.0\n")
    assert not window.load_poses(str(bag))
    assert "no poses loaded" in "\n".join(window.view.overlay_lines)
    assert window.load_poses(demo_data["poses"])
    window._update_overlay()
    text = "\n".join(window.view.overlay_lines)
    assert "no poses loaded" not in text and "robot  x" in text
