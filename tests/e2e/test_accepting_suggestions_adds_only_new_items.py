"""Enter after G turns the dashed suggestion arrows into the relations' arrows: no canvas item
is built, no box or earlier arrow is touched, and the matrix repaints only the accepted cells
(a 30-box frame's 870 suggestions used to take half a second: every one rebuilt arrows, refit
the matrix and repainted every cell)."""

from dense_helpers import Census, arrow_objects, box_objects, same_cells, write_grid
from gui_helpers import key
from PyQt5.QtCore import Qt

EARLIER = [(1, "left of", 2), (2, "right of", 1), (3, "above", 5)]


def test_accepting_suggestions_adds_only_new_items(make_window, tmp_path, monkeypatch):
    write_grid(tmp_path / "img", 6, EARLIER)
    window = make_window(tmp_path / "img")
    census = Census(window, monkeypatch)
    key(window, Qt.Key_G)
    pending = dict(window.scene.pending_items)
    assert len(pending) == len(window.editor.suggestions) >= 25
    earlier, boxes = arrow_objects(window), box_objects(window)
    earlier_lines = {rid: item.line() for rid, item in earlier.items()}

    census.start()
    key(window, Qt.Key_Return)
    ann = window.doc.ann
    assert len(ann.relations) == len(EARLIER) + len(pending)
    assert not window.scene.pending_items and not window.editor.suggestions
    assert census.made == {"arrows": 0, "boxes": 0}
    for rid, item in window.scene.arrows.items():
        rel = ann.relations[rid]
        if rid in earlier:
            assert item is earlier[rid] and item.line() == earlier_lines[rid]
        else:  # the suggestion's own arrow, now solid and labelled with the predicate
            assert item is pending[(rel.subject_id, rel.object_id)]
            assert not item.pending and item.tag.text() == rel.predicate
    assert all(window.scene.boxes[b] is item for b, item in boxes.items())
    accepted = set(pending)
    assert census.resets == 0 and census.cells and census.cells <= accepted
    assert same_cells(window)
    assert window.doc.undo_stack.count() == 1  # one undo step
