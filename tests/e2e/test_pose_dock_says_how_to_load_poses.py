"""With no pose file, the Robot Pose dock's File row says how to load one ("none: File → Load
Robot Poses…"); the dock was a column of dashes. Also after another folder drops the poses."""

from labelimg_rel.gui.panels.pose_panel import NO_POSES


def test_pose_dock_says_how_to_load_poses(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    source = window.pose_panel.values["source"]
    assert source.text() == NO_POSES
    assert "Load Robot Poses" in window.acts.poses.text().replace("&", "")  # the menu it names
    window.load_poses(demo_data["poses"])
    assert source.text() == "poses.csv"
    other = tmp_path / "other"
    other.mkdir()
    window.open_dir(str(other))  # another folder: its poses are not these
    assert source.text() == NO_POSES
