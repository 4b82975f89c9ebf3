"""Hovering a Predictions threshold slider (or its value) says what the threshold hides and
shows and that the frame ranking follows it: the sliders had no tooltip at all."""

from __future__ import annotations

from PyQt5.QtCore import QEvent
from PyQt5.QtGui import QHelpEvent
from PyQt5.QtWidgets import QApplication, QToolTip
from test_files_list_ranks_by_disagreement import labelled, predictions


def hover_tip(qtbot, widget) -> str:
    """The tooltip a resting pointer brings up over ``widget`` (Qt's own ToolTip event)."""
    centre = widget.rect().center()
    event = QHelpEvent(QEvent.Type.ToolTip, centre, widget.mapToGlobal(centre))
    QApplication.sendEvent(widget, event)
    qtbot.waitUntil(QToolTip.isVisible, timeout=3000)
    text = QToolTip.text()
    QToolTip.hideText()
    return text


def test_threshold_sliders_explain_themselves(make_window, tmp_path, qtbot):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)
    window = make_window(folder)
    panel = window.predictions
    assert panel.load(predictions(tmp_path, ["a.jpg"]))
    qtbot.waitUntil(panel.dock.isVisible)
    box_tip = hover_tip(qtbot, panel.box_slider)
    assert "boxes scored below this are hidden" in box_tip
    assert "missing box" in box_tip and "ranking" in box_tip and "N" in box_tip
    rel_tip = hover_tip(qtbot, panel.rel_slider)
    assert "relations scored below this are hidden" in rel_tip
    assert "label error" in rel_tip and "ranking" in rel_tip
    assert hover_tip(qtbot, panel.rel_value) == rel_tip  # the value beside it says the same
