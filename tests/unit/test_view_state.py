"""Suggestions and hidden boxes are plain objects: one state that the canvas, the matrix and the
objects list follow, kept true by the edit controller without any view."""

from labelimg_rel.gui import commands as cmd
from labelimg_rel.gui.document import AnnotationDocument
from labelimg_rel.gui.editing import EditController
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.view_state import BoxVisibility, Suggestions


def test_suggestions_tell_observers_only_what_changed():
    store, seen = Suggestions(), []
    store.observe(lambda added, removed: seen.append((sorted(added), sorted(removed))))
    store.replace([(1, "left of", 2), (2, "right of", 1), (1, "above", 3)])
    assert len(store) == 3 and store.predicate(2, 1) == "right of" and (1, 3) in store
    store.discard((2, 1))
    store.discard((2, 1))  # nothing left to drop: no call
    store.discard_box(3)
    assert seen == [([(1, 2), (1, 3), (2, 1)], []), ([], [(2, 1)]), ([], [(1, 3)])]
    assert store.triples() == [(1, "left of", 2)]
    store.clear()
    assert not store and seen[-1] == ([], [(1, 2)])


def test_box_visibility_reset_shows_every_box():
    vis, seen = BoxVisibility(), []
    vis.observe(lambda bid, visible: seen.append((bid, visible)))
    vis.set_visible(4, False)
    vis.set_visible(4, False)  # no change: no call
    assert not vis.is_visible(4) and vis.hidden() == {4}
    vis.reset()
    assert vis.is_visible(4) and seen == [(4, False), (None, True)]


def _controller(qtbot):
    doc = AnnotationDocument()
    ann = ImageAnnotation(filename="a.jpg", width=400, height=300)
    for x in (10, 150, 290):
        ann.add_box("cup", (x, 100, x + 80, 180))
    doc.load(ann, "a.jpg", None)
    editor = EditController(doc, None, load_label_set(), None)
    return doc, editor


def test_suggest_and_accept_without_a_canvas(qtbot):
    doc, editor = _controller(qtbot)
    assert editor.suggest() == 6 and len(editor.suggestions) == 6
    predicate = editor.suggestions.predicate(1, 2)
    editor.accept_pending(1, 2)
    assert [r.key for r in doc.ann.relations.values()] == [(1, predicate, 2)]
    assert (1, 2) not in editor.suggestions and len(editor.suggestions) == 5
    assert editor.accept_all_pending() == 5 and not editor.suggestions
    assert doc.undo_stack.count() == 2  # one accepted, then the rest as one step


def test_a_box_edit_or_a_new_image_makes_suggestions_stale(qtbot):
    doc, editor = _controller(qtbot)
    editor.suggest()
    assert editor.apply("Move", [cmd.SetBoxRect(doc, 3, (300, 100, 390, 180))])
    assert editor.suggestions.pairs() == [(1, 2), (2, 1)]
    doc.load(doc.ann, "a.jpg", None)
    assert not editor.suggestions


def test_many_suggestions_dropped_at_once_are_one_notice():
    store, seen = Suggestions(), []
    store.replace([(1, "left of", 2), (2, "right of", 1), (1, "above", 3), (3, "below", 2)])
    store.observe(lambda added, removed: seen.append(sorted(removed)))
    store.discard_pairs([(1, 2), (2, 1), (1, 2), (5, 6)])  # repeats and strangers: ignored
    store.discard_boxes([3, 9])
    store.discard_boxes([9])  # nothing left to drop: no call
    assert seen == [[(1, 2), (2, 1)], [(1, 3), (3, 2)]] and not store
