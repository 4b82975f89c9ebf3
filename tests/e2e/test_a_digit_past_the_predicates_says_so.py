"""A digit past the predicate list (7 with four predicates) on a picked pair said nothing and
did nothing; the status bar now says how many predicates there are and that R picks by name.
A digit within the list still relates the pair."""

from gui_helpers import key, two_boxes_picked
from PyQt5.QtCore import Qt


def test_a_digit_past_the_predicates_says_so(make_window, tmp_path):
    window = two_boxes_picked(make_window, tmp_path / "img", ("cup", "plate"))
    count = len(window.editor.labels.predicates)
    assert count < 7
    key(window, Qt.Key_7)
    assert window.statusBar().currentMessage() == (
        f"No predicate 7: there are {count} (keys 1-{count}); R picks any predicate by name")
    assert not window.doc.ann.relations and window.scene.pair() == (1, 2)
    key(window, Qt.Key_1)
    rel = next(iter(window.doc.ann.relations.values()))
    assert (rel.subject_id, rel.predicate, rel.object_id) == (
        1, window.editor.labels.predicates[0], 2)
