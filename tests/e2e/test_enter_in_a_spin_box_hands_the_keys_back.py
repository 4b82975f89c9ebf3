"""Enter (or Esc) in a dock's spin box hands the keys back to the canvas, as in the file
filter: after typing a tolerance into the Robot Pose dock and pressing Enter, D and A stayed in
the spin box and the image never changed."""

from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest


def _type_into(spin, text: str) -> None:
    QTest.mouseClick(spin.lineEdit(), Qt.LeftButton)  # where the user clicks: the number
    assert spin.hasFocus() or spin.lineEdit().hasFocus()
    spin.selectAll()
    QTest.keyClicks(spin, text)


def test_enter_in_a_spin_box_hands_the_keys_back(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_dock.raise_()
    spin = window.pose_panel.tolerance
    qtbot.waitUntil(spin.isVisible)
    _type_into(spin, "35")
    QTest.keyClick(spin, Qt.Key_Return)
    assert spin.value() == 35.0  # Enter still sets the value
    assert window.view.hasFocus()
    first = window.current
    QTest.keyClick(window.view, Qt.Key_D)  # the next key reaches the canvas
    qtbot.waitUntil(lambda: window.current != first)
    _type_into(window.pose_panel.offset, "5")
    QTest.keyClick(window.pose_panel.offset, Qt.Key_Escape)
    assert window.view.hasFocus()
    key(window, Qt.Key_A)
    qtbot.waitUntil(lambda: window.current == first)
