"""At 1366x768 every dock tab bar shows all its titles whole, without scroll arrows: a tab
scrolled out of sight ("Vers" cut at the edge, the Versions dock beyond it) is a dock the user
cannot find. Checked as the window starts, with Versions (Ctrl+H) open, and with every dock that
starts closed opened one after another (History, Calibration, Predictions, Versions): as tabs
below they scrolled "Files" and "Objects" out of sight."""

from PyQt5.QtCore import QRect
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QDockWidget, QTabBar

from labelimg_rel.gui.window_layout import apply_default_geometry

LAPTOP = QRect(0, 0, 1366, 768)


def _settle() -> None:
    for _ in range(3):
        QApplication.processEvents()
        QTest.qWait(10)


def _scrolling_bars(window) -> list[str]:
    out = []
    for bar in window.findChildren(QTabBar):
        if not bar.isVisible() or bar.count() < 2:
            continue
        titles = [bar.tabText(i) for i in range(bar.count())]
        needed = sum(bar.tabRect(i).width() for i in range(bar.count()))
        if needed > bar.width():
            out.append(f"{titles}: {needed} px of tabs in {bar.width()} px")
    return out


def test_every_dock_tab_title_shows_whole_at_1366x768(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    apply_default_geometry(window, LAPTOP)
    _settle()
    assert not _scrolling_bars(window)
    in_front = {bar.tabText(bar.currentIndex()) for bar in window.findChildren(QTabBar)
                if bar.isVisible()}
    assert "Predicates" in in_front, in_front  # the dock a session starts from
    window.versions.action.trigger()  # Ctrl+H: the Versions dock opens where it lives
    _settle()
    assert window.versions.dock.isVisible()
    assert not _scrolling_bars(window)


def test_every_dock_tab_title_shows_whole_with_the_closed_docks_opened(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    apply_default_geometry(window, LAPTOP)
    _settle()
    opened = [window.history_dock.toggleViewAction(), window.acts.calibrate,
              window.predictions_dock.toggleViewAction(), window.versions.action]
    for action in opened:  # as the user does: View menu, File → Calibrate Camera, Ctrl+H
        action.trigger()
        _settle()
        assert not _scrolling_bars(window), action.text()
    for dock in (window.history_dock, window.calibration_dock, window.predictions_dock,
                 window.versions.dock, window.pose_dock, window.findChild(QDockWidget,
                                                                         "files_dock")):
        assert dock.isVisible() and not dock.isFloating(), dock.windowTitle()
    window.acts.calibrate.trigger()  # calibrating off, on again: still whole
    _settle()
    window.acts.calibrate.trigger()
    _settle()
    assert window.calibration_dock.isVisible()
    assert not _scrolling_bars(window)
