"""Del and Space say in the status bar what they did: on a frame of a dozen arrows nothing on
screen said that a box's relations went with it, or that Space had set (or taken off) the
verified mark."""

from gui_helpers import answer_next_dialog, click_box, key
from PyQt5.QtCore import Qt

LABELLED_FRAME = 5  # demo frame: 4 boxes, 12 relations (6 touch each box)


def _message(window) -> str:
    return window.statusBar().currentMessage()


def test_deleting_a_box_says_how_many_relations_went_with_it(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[LABELLED_FRAME])
    ann = window.doc.ann
    box_id = min(ann.boxes)
    touching = sum(1 for r in ann.relations.values() if box_id in (r.subject_id, r.object_id))
    assert touching
    click_box(window, box_id)
    key(window, Qt.Key_Delete)
    qtbot.waitUntil(lambda: box_id not in window.doc.ann.boxes)
    assert _message(window) == (f"Deleted 1 box and {touching} relations "
                                "(Ctrl+Z brings them back)")


def test_deleting_a_relation_says_how_many_went(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[LABELLED_FRAME])
    rel_id = min(window.doc.ann.relations)
    before = len(window.doc.ann.relations)
    window.relations_panel.select_ids([rel_id])
    asked = answer_next_dialog(keys=(Qt.Key_Y,))  # "Also delete the inverse?": yes
    key(window, Qt.Key_Delete)
    qtbot.waitUntil(lambda: rel_id not in window.doc.ann.relations)
    gone = before - len(window.doc.ann.relations)
    assert asked and gone == 2  # the demo's relations come in inverse pairs
    assert _message(window) == "Deleted 2 relations (Ctrl+Z brings them back)"


def test_space_says_whether_the_frame_is_now_verified(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[LABELLED_FRAME])
    was = window.doc.ann.verified
    key(window, Qt.Key_Space)
    qtbot.waitUntil(lambda: window.doc.ann.verified != was)
    first = _message(window)
    key(window, Qt.Key_Space)
    qtbot.waitUntil(lambda: window.doc.ann.verified == was)
    second = _message(window)
    on, off = (first, second) if not was else (second, first)
    assert on == "Marked verified (Space again takes the mark off)"
    assert off == "Verified mark taken off"
