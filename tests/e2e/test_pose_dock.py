"""The robot pose dock and overlay follow the current image; the position is saved with it."""

from PyQt5.QtCore import Qt

from labelimg_rel.formats.image_stamps import stamp_from_name
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.formats.voc import read_voc
from tests.gui_helpers import key


def test_dock_shows_the_synced_pose_after_d_and_saves_it(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.load_poses(demo_data["poses"])
    track = load_poses(demo_data["poses"])
    key(window, Qt.Key_D)
    name = window.current
    t = stamp_from_name(name)
    i = abs(track.stamps_ns - t).argmin()
    x, y, z = track.xyz[i]
    values = window.pose_panel.values
    assert values["x"].text() == f"{x:.4f}" and values["z"].text() == f"{z:.4f}"
    assert values["stamp"].text() == str(track.stamps_ns[i])
    assert values["dt"].text() == f"{(track.stamps_ns[i] - t) / 1e6:+.1f} ms"
    assert values["summary"].text() == "6 / 6 images"
    assert any(line.startswith("robot  x") for line in window.view.overlay_lines)
    key(window, Qt.Key_Space)
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = read_voc(window.dataset.save_path(name)).robot_position
    assert saved.stamp_ns == track.stamps_ns[i] and abs(saved.x - x) < 1e-12
    assert saved.frame == "base_link"


def test_unmatched_frames_are_marked_in_the_file_list(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.offset.setValue(5000.0)  # a wrong clock offset: nothing matches
    model = window.files_panel.model
    assert model.unmatched == set(window.dataset.images)
    assert "[no pose]" in model.data(model.index(0))
    assert window.pose_panel.values["dt"].text().startswith("no pose")


def test_a_bad_pose_file_is_a_dialog_not_a_crash(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    bad = tmp_path / "p.csv"
    bad.write_text("a,b\n1,2\n")
    assert window.load_poses(str(bad)) is False
    assert "no position columns" in window.last_error
