"""The Objects dock says how many boxes the image has, how many are hidden and what its ticks
do; the line follows edits, undo and the ticks. The dock listed boxes with checkboxes and no
word on either."""

from gui_helpers import key
from PyQt5.QtCore import QPoint, Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QDockWidget


def test_objects_dock_counts_its_boxes(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    panel = window.objects_panel
    summary = panel.summary
    assert summary.text() == "4 boxes · untick to hide one"
    window.findChild(QDockWidget, "objects_dock").raise_()
    qtbot.waitUntil(panel.list.isVisible)
    rect = panel.list.visualItemRect(panel.list.item(0))
    tick = QPoint(rect.left() + 10, rect.center().y())  # the tick box at the row's left
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton, pos=tick)
    qtbot.waitUntil(lambda: summary.text() == "4 boxes, 1 hidden")
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton, pos=tick)
    qtbot.waitUntil(lambda: summary.text() == "4 boxes · untick to hide one")
    second = panel.list.visualItemRect(panel.list.item(1))
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton,
                     pos=QPoint(second.left() + 80, second.center().y()))  # its name: selects
    assert window.selection.boxes == [2]
    key(window, Qt.Key_Delete)
    qtbot.waitUntil(lambda: summary.text().startswith("3 boxes"))
    key(window, Qt.Key_Z, Qt.ControlModifier)
    qtbot.waitUntil(lambda: summary.text().startswith("4 boxes"))
