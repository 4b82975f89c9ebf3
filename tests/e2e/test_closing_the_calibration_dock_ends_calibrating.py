"""Closing the Calibration dock (its title bar's x) ends calibrating: File → Calibrate Camera is
unticked and a click on the canvas selects the box under it again. Before, calibrating stayed
on with its dock gone, and every click was quietly taken as an end-effector click."""

from gui_helpers import click_box
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QAbstractButton


def _close_button(dock) -> QAbstractButton:
    return next(b for b in dock.findChildren(QAbstractButton)
                if b.objectName() == "qt_dockwidget_closebutton")


def test_closing_the_calibration_dock_ends_calibrating(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.acts.calibrate.trigger()
    dock = window.calibration_dock
    qtbot.waitUntil(dock.isVisible)
    assert window.acts.calibrate.isChecked() and window.calibration.active
    QTest.mouseClick(_close_button(dock), Qt.LeftButton)
    qtbot.waitUntil(lambda: not dock.isVisible())
    assert not window.acts.calibrate.isChecked() and not window.calibration.active
    clicks_before = dict(window.calibration.clicks)
    click_box(window, 1)
    assert window.selection.boxes == [1]  # the click selects again
    assert window.calibration.clicks == clicks_before  # and is no end-effector click


def test_the_calibration_dock_switched_to_another_tab_keeps_calibrating(make_window, demo_data,
                                                                       qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.acts.calibrate.trigger()
    qtbot.waitUntil(window.calibration_dock.isVisible)
    for dock in window.tabifiedDockWidgets(window.calibration_dock):
        dock.raise_()  # another tab in front: the dock is behind, not closed
    QTest.qWait(20)
    assert window.acts.calibrate.isChecked() and window.calibration.active
