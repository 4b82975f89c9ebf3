"""The Predictions dock's slider values show whole in a 1350 px window (a 1366x768 screen):
its long checkbox, "Rank frames by disagreement (Files list and N)", made the panel wider
than the dock at a 10 pt font, so "0.50" and "0.20" were cut to "0.5" and "0.2"."""

from __future__ import annotations

import pytest
from PyQt5.QtWidgets import QApplication
from test_files_list_ranks_by_disagreement import labelled, predictions


@pytest.fixture
def ten_point():
    app = QApplication.instance()
    old = app.font()
    font = app.font()
    font.setPointSizeF(10.0)  # a common desktop size (Xvfb's default is 9 pt)
    app.setFont(font)
    yield
    app.setFont(old)


def test_threshold_values_show_whole(ten_point, make_window, tmp_path, qtbot):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)
    window = make_window(folder)
    window.resize(1350, 720)
    panel = window.predictions
    assert panel.load(predictions(tmp_path, ["a.jpg"]))
    area = panel.dock.widget()  # the scroll area the panel sits in
    qtbot.waitUntil(lambda: panel.dock.isVisible() and panel.dock.width() < 400)
    viewport = area.viewport()
    qtbot.waitUntil(lambda: panel.width() >= viewport.width())  # laid out in the dock
    for value in (panel.box_value, panel.rel_value):
        right = value.mapTo(viewport, value.rect().topRight()).x()
        assert right < viewport.width(), value.text()  # inside what the dock shows
        assert value.width() >= value.fontMetrics().horizontalAdvance(value.text())
    assert not area.horizontalScrollBar().isVisible()  # nothing wider than the dock
    assert panel.n_follows.isVisible() and "Files list" in panel.n_follows.toolTip()
