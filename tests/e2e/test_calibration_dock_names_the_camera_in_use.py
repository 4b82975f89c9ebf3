"""Before any click, the Calibration dock names the camera in use: it said "No fit yet" while
the folder's camera.json drew the end-effector marker, as if there were no camera at all."""

from labelimg_rel.demo import write_demo


def test_calibration_dock_names_the_camera_in_use(make_window, tmp_path, qtbot):
    demo = write_demo(str(tmp_path / "d"), n=6, width=480, height=270)
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.acts.calibrate.trigger()
    status = window.calibration.status
    qtbot.waitUntil(lambda: status.isVisible())
    assert status.text().startswith("In use: camera.json")
    assert "Click the end effector" in status.text()

    window.calibration.camera.clear()  # no camera any more: nothing is said to be in use
    assert status.text() == "No fit yet"
