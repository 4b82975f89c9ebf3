"""Deleting the box picked as subject clears the Predicates header: it went on naming a box
that was gone ("Subject: red container #1 — now click the object box")."""

from gui_helpers import click_box, key
from PyQt5.QtCore import Qt

LABELLED_FRAME = 5  # demo frame: 4 boxes, 12 relations


def test_deleting_the_picked_subject_clears_the_predicates_header(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[LABELLED_FRAME])
    box_id = min(window.doc.ann.boxes)
    label = window.doc.ann.boxes[box_id].label
    click_box(window, box_id)
    header = window.relations_panel.pair_label
    qtbot.waitUntil(lambda: f"{label} #{box_id}" in header.text())

    key(window, Qt.Key_Delete)
    qtbot.waitUntil(lambda: box_id not in window.doc.ann.boxes)
    qtbot.waitUntil(lambda: f"#{box_id}" not in header.text())
    assert header.text() == "Click a subject box, then an object box."
    assert not any(b.isEnabled() for b in window.relations_panel.predicate_buttons)

    key(window, Qt.Key_Z, Qt.ControlModifier)  # the box back: no pick comes back with it
    qtbot.waitUntil(lambda: box_id in window.doc.ann.boxes)
    assert header.text() == "Click a subject box, then an object box."
