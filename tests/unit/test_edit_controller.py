"""The edit controller is the one way an edit reaches the document: it refuses on a read-only
image (saying so once), groups several commands into one undo step, and works without a
canvas."""

from labelimg_rel.gui import commands as cmd
from labelimg_rel.gui.document import AnnotationDocument
from labelimg_rel.gui.editing import EditController
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set


def controller(qtbot):
    doc = AnnotationDocument()
    doc.load(ImageAnnotation(filename="a.jpg", width=100, height=80), "a.jpg", None)
    editor = EditController(doc, None, load_label_set(), None)
    said: list[str] = []
    editor.message.connect(said.append)
    return doc, editor, said


def test_several_commands_are_one_undo_step(qtbot):
    doc, editor, _said = controller(qtbot)
    assert editor.apply("Two boxes", [cmd.AddBox(doc, "cup", (1, 1, 10, 10)),
                                      cmd.AddBox(doc, "cup", (20, 1, 30, 10))])
    assert len(doc.ann.boxes) == 2 and doc.undo_stack.count() == 1
    doc.undo_stack.undo()
    assert not doc.ann.boxes


def test_read_only_is_refused_once_with_the_reason(qtbot):
    doc, editor, said = controller(qtbot)
    doc.ann.add_box("bowl", (40, 40, 60, 60))
    doc.load(doc.ann, "a.jpg", "a.xml", read_only_reason="not well-formed XML")
    assert not editor.apply("A box", [cmd.AddBox(doc, "cup", (1, 1, 10, 10))])
    assert len(doc.ann.boxes) == 1 and doc.undo_stack.count() == 0
    assert said == ["Read-only: not well-formed XML"]
    assert not editor.edit_box_rect(1, (0, 0, 5, 5), "Move box")  # the canvas' intent too
    assert doc.ann.boxes[1].rect == (40, 40, 60, 60)
    assert not editor.apply("nothing", [])
