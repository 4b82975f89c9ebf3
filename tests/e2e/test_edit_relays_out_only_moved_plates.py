"""Nudging a box places again only the plates of its own arrows (and its label): the plates of
the arrows it does not touch are not laid out anew and stay where they were. Stepping back to
an image places nothing: its layout is remembered."""

from gui_helpers import click_box, key
from PyQt5.QtCore import Qt
from test_one_paint_per_switch import labelled_frames

from labelimg_rel.gui.canvas import plate_layout


def _count_placements(monkeypatch) -> list[int]:
    """How many plates the layout looks for a spot for (one call of the candidate walk each)."""
    calls = [0]
    original = plate_layout._candidates

    def counting(*args, **kwargs):
        calls[0] += 1
        return original(*args, **kwargs)

    monkeypatch.setattr(plate_layout, "_candidates", counting)
    return calls


def test_nudging_a_box_lays_out_only_the_plates_of_its_arrows(make_window, tmp_path, qtbot,
                                                              monkeypatch):
    labelled_frames(tmp_path / "img", boxes_in_frame=lambda _i: 4)
    window = make_window(tmp_path / "img")
    scene = window.scene
    click_box(window, 1)
    assert scene.selected_box_ids() == [1]
    before = {rid: a.placed for rid, a in scene.arrows.items()}
    mine = {rid for rid, a in scene.arrows.items() if 1 in a.pair}
    assert len(mine) == 6 and len(before) == 12
    calls = _count_placements(monkeypatch)
    key(window, Qt.Key_Right, Qt.ShiftModifier)  # 10 px right: one undoable move
    report = scene.ensure_layout()
    assert window.doc.ann.boxes[1].rect[0] == 363 + 10
    hidden_before = {rid for rid, r in before.items() if r is None}
    assert calls[0] <= len(mine | hidden_before) + 1, calls[0]
    assert report.placed_plates == calls[0]
    others = [rid for rid in before if rid not in mine and before[rid] is not None]
    moved = [rid for rid in others if scene.arrows[rid].placed != before[rid]]
    assert len(moved) <= 1, moved  # at most one that box 1's label now covers
    assert report.hidden_plates + len(report.plate_rects) == 12


def test_stepping_back_to_an_image_places_no_plate(make_window, tmp_path, qtbot, monkeypatch):
    labelled_frames(tmp_path / "img")
    window = make_window(tmp_path / "img")
    first = dict(window.scene.ensure_layout().plate_rects)
    key(window, Qt.Key_D)
    window.scene.ensure_layout()
    calls = _count_placements(monkeypatch)
    key(window, Qt.Key_A)
    report = window.scene.ensure_layout()
    assert calls[0] == 0 and report.placed_plates == 0
    assert report.plate_rects == first
