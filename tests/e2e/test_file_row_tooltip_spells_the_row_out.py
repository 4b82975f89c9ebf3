"""A Files list row's tooltip spells the row out whole: at 1366x768 the row is cut at the
dock's edge ("labelled 4b/12r ⚠ …", the issue count gone) and "4b/12r" was never explained."""

from PyQt5.QtCore import Qt


def test_file_row_tooltip_spells_the_row_out(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.files_panel.model.finish_scan()
    model = window.files_panel.model
    tips = {name: model.data(model.index(row), Qt.ToolTipRole)
            for row, name in enumerate(model.names)}
    with_issue = [name for name in model.names if model.infos[name].issues]
    assert with_issue, "the demo's mislabelled frame"
    tip = tips[with_issue[0]]
    assert tip.startswith(f"{with_issue[0]}: labelled, 4 boxes, 12 relations, 1 issue")
    unlabelled = next(n for n in model.names if not model.infos[n].boxes)
    assert "0 boxes" in tips[unlabelled]
