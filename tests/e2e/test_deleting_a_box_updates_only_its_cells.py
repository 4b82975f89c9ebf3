"""Deleting a box with 30 relations removes its matrix row and column, its box item and its 30
arrows, and nothing else; its undo brings back exactly those, its arrows the very items it had
(the matrix was rebuilt from scratch both ways, every other cell redone)."""

from dense_helpers import Census, arrow_objects, box_objects, free_spot, same_cells, write_grid
from gui_helpers import click, key
from PyQt5.QtCore import Qt

VICTIM = 6


def test_deleting_a_box_with_30_relations_updates_only_its_cells(make_window, tmp_path,
                                                                  monkeypatch):
    write_grid(tmp_path / "img", 16, all_pairs=True)
    window = make_window(tmp_path / "img")
    ann = window.doc.ann
    own = {r.id for r in ann.relations.values() if VICTIM in (r.subject_id, r.object_id)}
    assert len(own) == 30
    census = Census(window, monkeypatch)
    row = window.matrix_panel.model.ids.index(VICTIM)
    others = {rid: item for rid, item in arrow_objects(window).items() if rid not in own}
    boxes = {b: item for b, item in box_objects(window).items() if b != VICTIM}
    own_arrows = {rid: item for rid, item in arrow_objects(window).items() if rid in own}
    click(window, *free_spot(window, VICTIM))
    assert window.scene.selected_box_ids() == [VICTIM]

    panel = window.matrix_panel
    panel.select_pair(VICTIM, 7)  # the matrix's current cell is on the box's row
    census.start()
    key(window, Qt.Key_Delete)
    assert VICTIM not in window.doc.ann.boxes and len(window.doc.ann.relations) == 240 - 30
    assert census.made == {"arrows": 0, "boxes": 0}
    assert census.resets == 0 and not census.cells
    assert census.rows_removed == [row] and census.columns_removed == [row]
    assert window.scene.arrows == others and window.scene.boxes == boxes
    assert same_cells(window)
    here = panel.view.currentIndex()  # moved with its row, off the diagonal
    assert here.isValid() and here.row() == row and here.row() != here.column()

    census.start()
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert set(window.doc.ann.relations) == set(others) | own
    assert census.made == {"arrows": 0, "boxes": 1}  # its 30 arrows are the ones it had
    assert all(window.scene.arrows[rid] is item for rid, item in own_arrows.items())
    assert census.resets == 0
    assert census.rows_inserted == [row] and census.columns_inserted == [row]
    assert census.cells and all(VICTIM in pair for pair in census.cells)
    assert all(window.scene.arrows[rid] is item for rid, item in others.items())
    assert all(window.scene.boxes[b] is item for b, item in boxes.items())
    assert same_cells(window)
