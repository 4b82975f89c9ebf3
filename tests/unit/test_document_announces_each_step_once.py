"""A command step reaches the views twice: per id on the old signals (views that follow one item
keep working) and then once as a whole, a Change, so a dense step is one pass for a view."""

from labelimg_rel.gui import commands as cmd
from labelimg_rel.gui.document import AnnotationDocument, Change
from labelimg_rel.model import ImageAnnotation


def _doc(qtbot):
    doc = AnnotationDocument()
    ann = ImageAnnotation(filename="a.jpg", width=400, height=300)
    for x in (10, 150, 290):
        ann.add_box("cup", (x, 100, x + 80, 180))
    ann.add_relation(1, "left of", 2)
    ann.add_relation(3, "right of", 1)
    ann.add_relation(2, "left of", 3)
    doc.load(ann, "a.jpg", None)
    heard: list = []
    for name in ("relation_removed", "box_removed", "box_changed", "relation_changed"):
        getattr(doc, name).connect(lambda i, name=name: heard.append((name, i)))
    doc.changed.connect(lambda change: heard.append(("changed", change)))
    return doc, heard


def test_deleting_a_box_is_announced_per_id_then_as_one_change(qtbot):
    doc, heard = _doc(qtbot)
    doc.push(cmd.DeleteBoxes(doc, [1]))
    assert heard == [("relation_removed", 1), ("relation_removed", 2), ("box_removed", 1),
                     ("changed", Change(relations_removed=(1, 2), boxes_removed=(1,)))]
    heard.clear()
    doc.undo_stack.undo()
    assert heard[-1] == ("changed", Change(boxes=(1,), relations=(1, 2)))
    assert [h for h in heard if h[0] == "changed"] == heard[-1:]
    assert set(doc.ann.relations) == {1, 2, 3}


def test_accepting_many_relations_is_one_change_and_keeps_their_ids(qtbot):
    doc, heard = _doc(qtbot)
    doc.push(cmd.AddRelations(doc, [(2, "right of", 1), (3, "above", 2)], "Accept 2"))
    ids = tuple(sorted(set(doc.ann.relations) - {1, 2, 3}))
    assert [h for h in heard if h[0] == "changed"] == [("changed", Change(relations=ids))]
    assert doc.undo_stack.count() == 1 and doc.undo_stack.text(0) == "Accept 2"
    heard.clear()
    doc.undo_stack.undo()
    assert heard[-1] == ("changed", Change(relations_removed=ids))
    assert set(doc.ann.relations) == {1, 2, 3}
    doc.undo_stack.redo()
    assert tuple(sorted(set(doc.ann.relations) - {1, 2, 3})) == ids  # the same ids again
