"""The Predicates table keeps each box's id in sight when a name is too long for its column:
"orange container #2" showed as "orange …" at 1366x768 (wrapped, its id on a hidden line), so
two boxes of one label could not be told apart; the full name is in the cell's tooltip."""

from PyQt5.QtCore import QRect, Qt
from PyQt5.QtTest import QTest

from labelimg_rel.gui.window_layout import apply_default_geometry


def test_relation_table_keeps_box_ids_in_sight(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    apply_default_geometry(window, QRect(0, 0, 1366, 768))
    QTest.qWait(30)
    table, model = window.relations_panel.table, window.relations_panel.model
    assert model.rowCount() > 0
    metrics = table.fontMetrics()
    squeezed = 0
    for row in range(model.rowCount()):
        for col in (1, 3):
            index = model.index(row, col)
            text = model.data(index)
            room = table.columnWidth(col) - 8  # the cell's margins
            shown = metrics.elidedText(text, table.textElideMode(), room)
            squeezed += shown != text
            assert shown.endswith(text[text.rindex("#"):]), (text, shown)
            assert model.data(index, Qt.ToolTipRole) == text
    assert not table.wordWrap() and table.textElideMode() == Qt.ElideMiddle
    assert squeezed  # the demo's names do not fit whole at this width: the case in question
