"""Enter after G leaves every plate where the suggestion's plate was (centred on its old spot,
one " ?" shorter): the layout places nothing anew. It placed all of them again, as the accepted
relations' plates counted as new ones, and the reviewer's eye lost them."""

from dense_helpers import write_grid
from gui_helpers import key
from PyQt5.QtCore import Qt


def test_accepted_suggestions_keep_their_plates_where_they_were(make_window, tmp_path):
    write_grid(tmp_path / "img", 6, [(1, "left of", 2)])
    window = make_window(tmp_path / "img")
    scene = window.scene
    key(window, Qt.Key_G)
    before = scene.ensure_layout()
    pending = dict(before.pending_rects)
    assert len(pending) >= 20 and not before.dense
    kept = dict(before.plate_rects)
    suggested = len(window.suggestions)
    key(window, Qt.Key_Return)
    after = scene.ensure_layout()
    ann = window.doc.ann
    assert len(ann.relations) == 1 + suggested
    assert after.placed_plates == 0 and after.hidden_plates == before.hidden_plates
    for rid, rect in after.plate_rects.items():
        rel = ann.relations[rid]
        was = kept.get(rid) or pending[(rel.subject_id, rel.object_id)]
        assert rect.center() == was.center() and rect.width() <= was.width()
