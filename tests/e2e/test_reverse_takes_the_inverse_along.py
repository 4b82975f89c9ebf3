"""Ctrl+R on a relation made with inverse completion reversed it alone: the pair then said
both 'red left of orange' and 'red right of orange' (an issue at once), and the status bar said
nothing. Now its inverse is reversed with it in one undo step and the status bar says what
was reversed. With inverse completion off only the selected relation turns."""

from conftest import make_image
from gui_helpers import click_box, draw_box, key
from PyQt5.QtCore import Qt


def _two_boxes_related(make_window, tmp_path, inverse: bool):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    window = make_window(tmp_path / "img")
    if window.acts.inverse.isChecked() != inverse:
        window.acts.inverse.trigger()
    draw_box(window, "red container", (40, 40), (160, 140))
    draw_box(window, "orange container", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # red left of orange (+ orange right of red)
    return window


def triples(window):
    return sorted(r.key for r in window.doc.ann.relations.values())


def test_reverse_takes_the_inverse_along(make_window, tmp_path):
    window = _two_boxes_related(make_window, tmp_path, inverse=True)
    assert triples(window) == [(1, "left of", 2), (2, "right of", 1)]
    window.relations_panel.select_ids([1])
    steps = window.doc.undo_stack.count()
    key(window, Qt.Key_R, Qt.ControlModifier)
    assert triples(window) == [(1, "right of", 2), (2, "left of", 1)]
    assert window.statusBar().currentMessage() == (
        "Reversed #1: orange container left of red container (and its inverse #2)")
    assert window.issues_panel.issues == []
    assert window.doc.undo_stack.count() == steps + 1
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert triples(window) == [(1, "left of", 2), (2, "right of", 1)]


def test_reverse_without_inverse_completion_turns_one(make_window, tmp_path):
    window = _two_boxes_related(make_window, tmp_path, inverse=False)
    assert triples(window) == [(1, "left of", 2)]
    window.relations_panel.select_ids([1])
    key(window, Qt.Key_R, Qt.ControlModifier)
    assert triples(window) == [(2, "left of", 1)]
    assert window.statusBar().currentMessage() == (
        "Reversed #1: orange container left of red container")
