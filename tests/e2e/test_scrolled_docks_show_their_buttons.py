"""A dock that scrolls (Calibration, Versions) shows its buttons without scrolling at 1366x768:
its lists give up their preferred height first. Laid out at its preferred height (what a scroll
area does with a panel of wrapped text), the Calibration dock hid Save camera.json below the
fold and Versions its Restore button."""

from PyQt5.QtCore import QPoint, QRect
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QPushButton

from labelimg_rel.gui.window_layout import LIST_MIN_ROWS, apply_default_geometry


def _hidden_buttons(dock, buttons) -> list[str]:
    viewport = dock.widget().viewport()
    out = []
    for button in buttons:
        top = button.mapTo(viewport, QPoint(0, 0)).y()
        if top < 0 or top + button.height() > viewport.height():
            out.append(button.text())
    return out


def _at_laptop_size(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    apply_default_geometry(window, QRect(0, 0, 1366, 768))
    QTest.qWait(30)
    return window


def test_calibration_dock_shows_its_buttons_without_scrolling(make_window, demo_data, qtbot):
    window = _at_laptop_size(make_window, demo_data)
    window.acts.calibrate.trigger()
    qtbot.waitUntil(window.calibration_dock.isVisible)
    QTest.qWait(30)
    buttons = [b for b in window.calibration.findChildren(QPushButton)
               if b.text() in ("Remove click", "Save camera.json")]
    assert len(buttons) == 2
    assert _hidden_buttons(window.calibration_dock, buttons) == []
    clicks = window.calibration.points
    assert clicks.height() >= LIST_MIN_ROWS * clicks.fontMetrics().height()  # still a list


def test_versions_dock_shows_restore_without_scrolling(make_window, demo_data, qtbot):
    window = _at_laptop_size(make_window, demo_data)
    window.versions.action.trigger()  # Ctrl+H
    qtbot.waitUntil(window.versions.dock.isVisible)
    QTest.qWait(30)
    assert _hidden_buttons(window.versions.dock, [window.versions.panel.restore_button]) == []
