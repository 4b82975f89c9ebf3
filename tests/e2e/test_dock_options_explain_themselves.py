"""Every option and command button in the Robot Pose and Predicates docks says what it does on
hover: the pose dock's Tolerance, Clock offset and Interpolate had no word on what they change
(the commands' --tolerance-ms / --offset-ms / --interpolate each have a line), nor did Reverse,
Delete and Create predicate on which relations they act."""

from PyQt5.QtWidgets import QAbstractButton, QAbstractSpinBox


def _untold(panel) -> list[str]:
    out = []
    for widget in panel.findChildren((QAbstractButton, QAbstractSpinBox)):
        if not widget.isVisibleTo(panel) or widget.toolTip().strip():
            continue
        text = widget.text() if isinstance(widget, QAbstractButton) else type(widget).__name__
        if text.strip():  # Qt's own bare arrow buttons (no text) are not ours
            out.append(text)
    return out


def test_dock_options_explain_themselves(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    pose = window.pose_panel
    assert _untold(pose) == []
    assert "--tolerance-ms" in pose.tolerance.toolTip()
    assert "--offset-ms" in pose.offset.toolTip()
    assert "--interpolate" in pose.interpolate.toolTip()
    assert _untold(window.relations_panel) == []
    assert "(R)" in window.relations_panel.create_button.toolTip()
