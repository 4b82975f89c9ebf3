"""The History dock's first row, the state before any edit, reads "As opened" (Qt's default
"<empty>" read like a broken list); a click on it goes back there, as before."""

from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest


def test_undo_history_starts_with_the_image_as_opened(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.history_dock.toggleViewAction().trigger()
    view = window.undo_view
    qtbot.waitUntil(view.isVisible)
    assert view.model().data(view.model().index(0, 0)) == "As opened"
    key(window, Qt.Key_Space)  # one edit: verify
    assert view.model().rowCount() == 2
    first = view.visualRect(view.model().index(0, 0)).center()
    QTest.mouseClick(view.viewport(), Qt.LeftButton, pos=first)  # back to the first row
    assert not window.doc.ann.verified
