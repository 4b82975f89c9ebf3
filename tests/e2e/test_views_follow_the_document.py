"""Every view follows the document: the Predicates dock header after a change, the file list's
counts after undo, and the title's "*" after undoing back to the saved state."""

from gui_helpers import click_box, key
from PyQt5.QtCore import Qt

CORRECT_FRAME = 5  # demo frame: 4 boxes, 12 right relations


def _row_text(window) -> str:
    model = window.files_panel.model
    return model.index(model.row_of(window.current)).data()


def test_predicates_header_shows_the_predicate_after_a_change(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    window.acts.inverse.trigger()  # off: the change asks nothing
    ann = window.doc.ann
    rel = next(r for r in ann.relations.values() if r.predicate == "left of")
    window.relations_panel.select_ids([rel.id])  # a row of the table, as a click does
    header = window.relations_panel.pair_label
    assert f"#{rel.id}:" in header.text() and "left of" in header.text()
    key(window, Qt.Key_2)  # 2 = "right of", on the canvas
    assert ann.relations[rel.id].predicate == "right of"
    assert "right of" in header.text() and "left of" not in header.text()
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert "left of" in header.text() and "right of" not in header.text()


def test_file_list_counts_follow_undo(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    assert "4b/12r" in _row_text(window)
    click_box(window, 1)
    key(window, Qt.Key_Delete)  # the box and its 6 relations
    assert "3b/6r" in _row_text(window)
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert len(window.doc.ann.boxes) == 4 and not window.doc.is_dirty()
    assert "4b/12r" in _row_text(window)
    key(window, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert "3b/6r" in _row_text(window)


def test_title_loses_its_star_when_a_matrix_edit_is_undone(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    assert not window.isWindowModified()
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    rel = next(r for r in window.doc.ann.relations.values() if r.predicate == "left of")
    panel.select_pair(rel.subject_id, rel.object_id)
    key(window, Qt.Key_3, widget=panel.view)
    assert window.isWindowModified() and window.windowTitle().endswith("[*]")
    key(window, Qt.Key_Z, Qt.ControlModifier, widget=panel.view)
    assert not window.doc.is_dirty()
    assert not window.isWindowModified()
