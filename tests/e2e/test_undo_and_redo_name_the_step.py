"""Ctrl+Z and Ctrl+Y changed the frame and said nothing: among many arrows the user could not
tell what came back. The status bar now names the step undone or redone."""

from gui_helpers import key, two_boxes_picked
from PyQt5.QtCore import Qt


def test_undo_and_redo_name_the_step(make_window, tmp_path):
    window = two_boxes_picked(make_window, tmp_path / "img")
    key(window, Qt.Key_1)
    made = window.doc.undo_stack.undoText()
    assert made and len(window.doc.ann.relations) == 2
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert window.statusBar().currentMessage() == f"Undone: {made}"
    assert not window.doc.ann.relations
    key(window, Qt.Key_Y, Qt.ControlModifier)
    assert window.statusBar().currentMessage() == f"Redone: {made}"
    assert len(window.doc.ann.relations) == 2
