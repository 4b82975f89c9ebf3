"""The Predicates dock's filter box shows its choice whole at 1366x768: "Selected box only"
(what a click on a box switches it to) read "Selected bo"."""

from gui_helpers import click_box
from PyQt5.QtCore import QRect
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QStyle, QStyleOptionComboBox

from labelimg_rel.gui.window_layout import apply_default_geometry


def _text_room(combo) -> int:
    option = QStyleOptionComboBox()
    combo.initStyleOption(option)
    field = combo.style().subControlRect(QStyle.CC_ComboBox, option,
                                         QStyle.SC_ComboBoxEditField, combo)
    return field.width()


def test_relation_filter_shows_its_choice_whole(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    apply_default_geometry(window, QRect(0, 0, 1366, 768))
    QTest.qWait(30)
    combo = window.relations_panel.filter
    click_box(window, 1)  # the filter follows the selected box
    qtbot.waitUntil(lambda: combo.currentText() == "Selected box only")
    QTest.qWait(30)
    metrics = combo.fontMetrics()
    for i in range(combo.count()):
        text = combo.itemText(i)
        assert metrics.horizontalAdvance(text) <= _text_room(combo), text
    create = window.relations_panel.create_button
    assert create.visibleRegion().boundingRect().width() == create.width()  # not squeezed
    assert combo.geometry().right() <= combo.parentWidget().width()
