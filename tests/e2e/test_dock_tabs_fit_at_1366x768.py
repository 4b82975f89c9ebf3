"""At 1366x768 every dock tab bar shows all its titles whole, without scroll arrows: a tab
scrolled out of sight ("Vers" cut at the edge, the Versions dock beyond it) is a dock the user
cannot find. Checked as the window starts and with Versions (Ctrl+H) open. (History, Calibration
and Predictions start closed and join the lower tabs when opened: those then scroll.)"""

from PyQt5.QtCore import QRect
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QTabBar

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
