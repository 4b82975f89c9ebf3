"""At 1366x768 (the window at the size it starts with on that screen): no dock pushes the
window past the screen, the status bar shows a message whole beside the paths (paths are
elided, messages never), the Robot Pose dock's last row is visible, the Files list shows a
useful number of rows and the matrix shows all ten columns of a 10-box frame.

Qt 5's offscreen platform has one 800x600 screen whose size cannot be set, so the window is
sized for a 1366x768 screen's available area by the same function the window uses at start."""

from gui_helpers import key
from PyQt5.QtCore import QPoint, QRect, QSize, Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QDockWidget, QLabel

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.window_layout import apply_default_geometry
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image

LAPTOP = QRect(0, 0, 1366, 768)


def _laptop(window) -> QSize:
    apply_default_geometry(window, LAPTOP)
    QTest.qWait(30)
    return window.size()


def _settle() -> None:
    for _ in range(3):
        QApplication.processEvents()
        QTest.qWait(10)


def _fits(window, size: QSize) -> bool:
    hint = window.minimumSizeHint()
    return window.width() <= size.width() and window.height() <= size.height() and \
        hint.width() <= size.width() and hint.height() <= size.height()


def test_no_dock_pushes_the_window_past_the_screen(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    size = _laptop(window)
    assert size.width() <= 1366 and size.height() <= 768 - 40
    assert _fits(window, size)
    window.acts.calibrate.trigger()  # the Calibration dock opens and is raised
    _settle()
    assert window.calibration_dock.isVisible()
    assert _fits(window, size), (window.size(), window.minimumSizeHint())
    for dock in window.findChildren(QDockWidget):
        dock.show()
        dock.raise_()
        _settle()
        assert _fits(window, size), (dock.objectName(), window.size(),
                                     window.minimumSizeHint())


def _global(widget) -> QRect:
    return QRect(widget.mapToGlobal(QPoint(0, 0)), widget.size())


def test_status_bar_shows_a_message_whole_beside_the_paths(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    _laptop(window)
    bar = window.statusBar()
    for message in (f"Saved /home/annotator/datasets/run_0412/labels/{window.current[:-4]}.xml",
                    "12 suggestion(s): Enter accepts all, click one to accept, Shift+click to "
                    "change, Esc discards"):
        bar.showMessage(message, 10000)
        _settle()
        window.flow.plates_label.setText("8 plates hidden")  # a label that comes after it
        window.flow.plates_label.show()
        _settle()
        assert bar.shown_message() == message  # whole: the paths gave way
        labels = [w for w in bar.findChildren(QLabel, options=Qt.FindDirectChildrenOnly)
                  if w.isVisible() and w.width() > 1]
        left = min(_global(w).left() for w in labels)
        text_end = _global(bar).left() + 6 + bar.fontMetrics().horizontalAdvance(message)
        assert text_end < left, (text_end, left)  # the message ends before the first label
        rects = sorted((_global(w) for w in labels), key=QRect.left)
        for a, b in zip(rects, rects[1:], strict=False):  # labels do not overlap each other
            assert a.right() < b.left()
        assert all(r.right() <= _global(bar).right() for r in rects)
    label = window.session.label
    bar.clearMessage()  # the paths get their room back
    _settle()
    assert label.width() >= label.full_width() - 2
    assert "Images: " in label.text() and "Camera: camera.json" in label.text()
    huge = "Saved " + "/very/long/folder" * 40 + "/frame.xml (4 boxes)"
    bar.showMessage(huge, 10000)  # wider than the bar: shortened in the middle only
    _settle()
    shown = bar.shown_message()
    assert shown != huge and bar.fontMetrics().horizontalAdvance(shown) < bar.width()
    assert shown.startswith("Saved /very") and shown.endswith("frame.xml (4 boxes)")
    assert bar.toolTip() == huge and bar.currentMessage() == huge  # the message as given


def test_robot_pose_dock_shows_its_last_row(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    _laptop(window)
    window.pose_dock.raise_()
    _settle()
    area = window.pose_dock.widget()
    last = window.pose_panel.interpolate
    bottom = last.mapTo(area.viewport(), QPoint(0, last.height())).y()
    assert last.isVisible() and bottom <= area.viewport().height(), \
        (bottom, area.viewport().height())


def test_files_list_shows_at_least_eight_rows(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    _laptop(window)
    view = window.files_panel.view
    row = view.sizeHintForRow(0)
    assert row > 0 and view.viewport().height() >= 8 * row, (view.viewport().height(), row)


def test_matrix_shows_all_ten_columns(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (1000, 400))
    ann = ImageAnnotation(filename="a.png", width=1000, height=400)
    labels = ("red container", "orange container", "robot manipulator", "blue bowl", "cup")
    for i in range(10):
        ann.add_box(labels[i % 5], (10 + 98 * i, 100, 90 + 98 * i, 200))
    for i in range(1, 10):
        ann.add_relation(i, "right of", i + 1)
        ann.add_relation(i + 1, "left of", i)
    write_voc(ann, tmp_path / "img" / "a.xml")
    window = make_window(tmp_path / "img")
    _laptop(window)
    key(window, Qt.Key_M, Qt.ControlModifier)
    _settle()
    view = window.matrix_panel.view
    assert view.model().columnCount() == 10
    assert view.horizontalHeader().length() <= view.viewport().width(), \
        (view.horizontalHeader().length(), view.viewport().width())
    assert view.columnViewportPosition(9) + view.columnWidth(9) <= view.viewport().width()


def test_dock_tabs_keep_their_titles_whole_while_calibrating(make_window, demo_data):
    from PyQt5.QtWidgets import QTabBar

    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    _laptop(window)
    window.acts.calibrate.trigger()  # a tab where its title has room (DockColumn)
    _settle()
    bars = [b for b in window.findChildren(QTabBar, options=Qt.FindDirectChildrenOnly)
            if b.isVisible() and b.count() >= 2]
    assert bars
    for bar in bars:  # whole titles, scrolled when more than fit (the style's default elides)
        assert bar.elideMode() == Qt.ElideNone and bar.usesScrollButtons()
        for i in range(bar.count()):
            text = bar.tabText(i)
            assert bar.tabRect(i).width() >= bar.fontMetrics().horizontalAdvance(text), text
