"""W while calibrating draws the box the status bar asks for ("Drag a box on the image"): the
drag was taken as an end-effector click and no box came. After the box, clicks mark the end
effector again."""

from gui_helpers import click, draw_box


def test_w_draws_a_box_while_calibrating(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.acts.calibrate.trigger()
    qtbot.waitUntil(window.calibration_dock.isVisible)
    boxes_before = set(window.doc.ann.boxes)
    draw_box(window, "red container", start=(20, 20), end=(90, 80))
    qtbot.waitUntil(lambda: len(window.doc.ann.boxes) == len(boxes_before) + 1)
    assert window.calibration.clicks == {}  # the drag was no end-effector click
    assert window.acts.calibrate.isChecked()
    click(window, 200, 100)  # calibrating still: the next click marks the end effector
    assert list(window.calibration.clicks) == [window.current]
