"""With the matrix in front, Enter on G's suggestions fits the matrix once: the accepted
relations' cells and the suggestions the edit controller drops for them (in its own handler of
the same step) are one fit, not two (each a measure of the whole matrix: 43-55 ms CPU per edit
on 10 boxes). Undo, redo and G are one fit each too, and the sizes are still the right ones."""

from dense_helpers import write_grid
from gui_helpers import key
from PyQt5.QtCore import QEvent, QObject, Qt
from PyQt5.QtTest import QTest

N = 10


def _sizes(panel) -> tuple[list[int], list[int]]:
    view, n = panel.view, len(panel.model.ids)
    return [view.columnWidth(c) for c in range(n)], [view.rowHeight(r) for r in range(n)]


def test_accepting_suggestions_fits_the_matrix_once(make_window, tmp_path):
    write_grid(tmp_path / "img", N)
    window = make_window(tmp_path / "img")
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    assert not panel.visibleRegion().isEmpty()
    fits = []
    fit = panel._fit

    def counted(*args, **kwargs):
        fits.append(args)
        return fit(*args, **kwargs)

    panel._fit = counted
    panel.model.step_done.disconnect()
    panel.model.step_done.connect(panel._fit)
    panel.model.dataChanged.disconnect(panel._fit_outside_steps)
    panel.model.dataChanged.connect(panel._fit_outside_steps)

    key(window, Qt.Key_G)
    assert len(window.suggestions) == N * (N - 1)
    assert len(fits) == 1
    suggested = _sizes(panel)

    fits.clear()
    key(window, Qt.Key_Return)
    assert len(window.doc.ann.relations) == N * (N - 1) and not window.suggestions
    assert len(fits) == 1
    accepted = _sizes(panel)
    assert accepted != suggested  # "1 ?" became "1": the fit did run, after the texts changed
    view = panel.view
    view.resizeColumnsToContents()
    if view.horizontalHeader().length() > view.viewport().width():  # the panel's equal columns
        width = max(view.horizontalHeader().minimumSectionSize(), view.viewport().width() // N)
        for c in range(N):
            view.setColumnWidth(c, width)
    view.resizeRowsToContents()
    assert _sizes(panel) == accepted  # Qt's own measure of the final texts agrees

    for keys in ((Qt.Key_Z, Qt.ControlModifier),
                 (Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)):
        fits.clear()
        key(window, *keys)
        assert len(fits) == 1


class _Paints(QObject):
    def __init__(self, widget) -> None:
        super().__init__(widget)
        self.count = 0
        widget.installEventFilter(self)

    def eventFilter(self, _obj, event) -> bool:  # noqa: N802 - Qt's name
        self.count += event.type() == QEvent.Paint
        return False


def test_accepting_suggestions_repaints_the_matrix_once(make_window, tmp_path):
    """The fit's resized rows and columns do not repaint every cell a second time (Qt's table
    repaints resized sections from a zero timer, after the edit's own repaint)."""
    write_grid(tmp_path / "img", N)
    window = make_window(tmp_path / "img")
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    key(window, Qt.Key_G)
    QTest.qWait(200)  # G's own paints are over
    paints = _Paints(panel.view.viewport())
    key(window, Qt.Key_Return)
    QTest.qWait(200)  # every paint the edit causes, timers included
    assert len(window.doc.ann.relations) == N * (N - 1)
    assert paints.count == 1
