"""A camera loaded from File → Load Camera… shows on the canvas at once: the overlay names the
projected end effector without waiting for the next edit or image (it stayed silent until then)."""

import shutil

from labelimg_rel.demo import write_demo
from tests.gui_helpers import Answers


def test_a_camera_loaded_from_the_menu_shows_on_the_canvas_at_once(make_window, tmp_path):
    demo = write_demo(str(tmp_path / "d"), n=8, width=480, height=270)
    elsewhere = tmp_path / "calibrated.json"
    shutil.move(demo["camera"], elsewhere)  # the folder has no camera of its own
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    assert window.camera.path is None
    assert not any(line.startswith("camera") for line in window.view.overlay_lines)
    answers = Answers(elsewhere)
    window.acts.camera.trigger()
    assert answers.done and window.camera.path == str(elsewhere)
    assert window.camera.marker.isVisible()
    assert any("end effector at" in line for line in window.view.overlay_lines)
