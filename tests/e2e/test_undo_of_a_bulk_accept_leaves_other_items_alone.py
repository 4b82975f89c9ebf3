"""Undo and redo of "accept every suggestion" remove and bring back those relations' arrows and
matrix cells only: the boxes, the earlier arrows and the other cells are left as they were, and
the redo brings back the very arrows the undo took (the undo of 870 accepted relations repainted
every cell, and the redo built and laid out 870 new arrows, one pass each)."""

from dense_helpers import Census, arrow_objects, box_objects, same_cells, write_grid
from gui_helpers import key
from PyQt5.QtCore import Qt

EARLIER = [(1, "left of", 2), (2, "right of", 1), (3, "above", 5)]


def test_undo_of_a_bulk_accept_leaves_other_items_alone(make_window, tmp_path, monkeypatch):
    write_grid(tmp_path / "img", 6, EARLIER)
    window = make_window(tmp_path / "img")
    census = Census(window, monkeypatch)
    earlier = arrow_objects(window)
    earlier_lines = {rid: item.line() for rid, item in earlier.items()}
    key(window, Qt.Key_G)
    accepted = set(window.scene.pending_items)
    key(window, Qt.Key_Return)
    boxes = box_objects(window)

    def untouched() -> None:
        for rid, item in earlier.items():
            assert window.scene.arrows[rid] is item and item.line() == earlier_lines[rid]
        assert all(window.scene.boxes[b] is item for b, item in boxes.items())
        assert census.resets == 0 and not census.rows_removed and not census.rows_inserted
        assert census.cells and census.cells <= accepted
        assert same_cells(window)

    accepted_arrows = {rid: item for rid, item in arrow_objects(window).items()
                       if rid not in earlier}
    census.start()
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert set(window.scene.arrows) == set(earlier) == set(window.doc.ann.relations)
    assert census.made == {"arrows": 0, "boxes": 0}
    untouched()

    census.start()
    key(window, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    ann = window.doc.ann
    assert len(ann.relations) == len(EARLIER) + len(accepted)
    assert census.made == {"arrows": 0, "boxes": 0}  # the accepted arrows themselves came back
    assert all(window.scene.arrows[rid] is item for rid, item in accepted_arrows.items())
    assert {(r.subject_id, r.object_id) for r in ann.relations.values()
            if r.id not in earlier} == accepted
    untouched()
