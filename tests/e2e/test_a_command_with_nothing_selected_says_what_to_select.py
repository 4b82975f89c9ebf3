"""Del, Ctrl+D, Ctrl+E and Ctrl+R with nothing selected say in the status bar what to select first;
they did nothing and said nothing. With a box selected they act as before."""

import pytest
from gui_helpers import click, key
from PyQt5.QtCore import Qt
from snapshot_scenes import _clear_spot


@pytest.mark.parametrize("keys, said", [
    ((Qt.Key_Delete, Qt.NoModifier), "Nothing selected to delete: click a box or an arrow first"),
    ((Qt.Key_D, Qt.ControlModifier), "Select a box to duplicate first"),
    ((Qt.Key_E, Qt.ControlModifier), "Select a box to relabel first (or double-click it)"),
    ((Qt.Key_R, Qt.ControlModifier), "Select an arrow (or a table row) to reverse first"),
])
def test_a_command_with_nothing_selected_says_what_to_select(keys, said, make_window,
                                                             demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.selection.boxes == [] and window.scene.selected_relation_ids() == []
    before = dict(window.doc.ann.boxes)
    key(window, *keys)
    assert window.statusBar().currentMessage() == said
    assert window.doc.ann.boxes == before and window.doc.undo_stack.count() == 0


def test_with_a_box_selected_delete_and_duplicate_act(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    click(window, *_clear_spot(window, 1))
    assert window.selection.boxes == [1]
    key(window, Qt.Key_D, Qt.ControlModifier)
    assert len(window.doc.ann.boxes) == 5
    key(window, Qt.Key_Delete)  # the duplicate is selected now
    assert len(window.doc.ann.boxes) == 4
