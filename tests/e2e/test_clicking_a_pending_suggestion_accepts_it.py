"""A click on a suggestion's dashed line accepts it, though pending arrows are no canvas items
(the arrow layer draws them): the relation is made with the suggested predicate, its arrow
joins the canvas as a real one, and the other suggestions stay."""

from dense_helpers import point_on, write_grid
from gui_helpers import click
from gui_helpers import key as press
from PyQt5.QtCore import Qt


def test_clicking_a_pending_suggestion_accepts_it(make_window, tmp_path):
    write_grid(tmp_path / "img", 30)
    window = make_window(tmp_path / "img")
    scene = window.scene
    press(window, Qt.Key_G)
    pair, spot = next((pair, p) for pair, a in scene.pending_items.items()
                      if (p := point_on(window, a)) is not None)
    arrow = scene.pending_items[pair]
    predicate = window.suggestions.predicate(*pair)
    click(window, *spot)
    ann = window.doc.ann
    assert [r.key for r in ann.relations.values()] == [(pair[0], predicate, pair[1])]
    rid = next(iter(ann.relations))
    assert scene.arrows[rid] is arrow and not arrow.pending and arrow in scene.items()
    assert pair not in scene.pending_items and len(scene.pending_items) == 869
