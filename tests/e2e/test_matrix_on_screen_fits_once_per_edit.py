"""With the matrix in front, an edit on a dense frame fits its cells once, measuring one cell per
distinct text instead of asking Qt to measure every cell (a 30-box matrix took 14,400 data()
calls, 190 ms, per fit, and Enter after G fitted it once per accepted relation); the sizes
are still exactly the ones Qt's own resize-to-contents gives."""

from dense_helpers import write_grid
from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.gui import commands as cmd

N = 12


def _qt_sizes(panel) -> tuple[list[int], list[int]]:
    """What QTableView.resize*ToContents makes of the matrix (with the panel's equal columns
    when they would not fit)."""
    view, n = panel.view, len(panel.model.ids)
    view.resizeColumnsToContents()
    room = view.viewport().width()
    if view.horizontalHeader().length() > room:
        width = max(view.horizontalHeader().minimumSectionSize(), room // n)
        for c in range(n):
            view.setColumnWidth(c, width)
    view.resizeRowsToContents()
    return _sizes(panel)


def _sizes(panel) -> tuple[list[int], list[int]]:
    view, n = panel.view, len(panel.model.ids)
    return [view.columnWidth(c) for c in range(n)], [view.rowHeight(r) for r in range(n)]


def test_the_matrix_on_screen_fits_once_per_edit_to_qts_own_sizes(make_window, tmp_path):
    write_grid(tmp_path / "img", N)
    window = make_window(tmp_path / "img")
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    assert panel.model.compact and not panel.visibleRegion().isEmpty()
    key(window, Qt.Key_G)  # pending cells read "1 ?": they wrap in narrow columns
    assert _sizes(panel) == _qt_sizes(panel)

    asked = [0]
    data = panel.model.data

    def counted(*args):
        asked[0] += 1
        return data(*args)

    panel.model.data = counted
    key(window, Qt.Key_Return)
    panel.model.data = data
    assert len(window.doc.ann.relations) == N * (N - 1)
    # Each cell's text once and a few cells measured (Qt measuring every cell asks ~16 per
    # cell per fit; the previous main fitted once per accepted relation: 610,560 here).
    assert asked[0] < 4 * N * N
    fitted = _sizes(panel)
    assert fitted == _qt_sizes(panel)

    # A cell with two predicates (two lines) and one outside the numbered set (initials).
    window.doc.push(cmd.AddRelation(window.doc, 1, "on top of", 2))
    assert panel.model.index_of(1, 2).data().count("\n") == 1
    assert _sizes(panel) == _qt_sizes(panel)
