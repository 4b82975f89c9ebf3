"""A labelme file with polygons, points... opens with its rectangles as boxes, and the window
says what it did not read (status bar and Issues dock), as ``convert`` does; a file of
rectangles only says nothing."""

import json

from conftest import make_image

from tests.unit.test_labelme_files_read import SHAPES, labelme_doc, rect

SKIPPED = "not rectangles not read (1 point, 2 polygon)"


def _folder(tmp_path, shapes):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (64, 48))
    (folder / "a.json").write_text(json.dumps(labelme_doc(shapes)))
    return folder


def test_labelme_shapes_that_are_not_boxes_are_named_in_the_window(make_window, tmp_path):
    window = make_window(_folder(tmp_path, SHAPES))
    assert window.doc.source_path.endswith("a.json")
    assert [b.label for b in window.doc.ann.boxes.values()] == ["cup", "plate"]
    said = window.statusBar().currentMessage()
    assert "a.json" in said and SKIPPED in said, said
    shown = [(i.kind, i.message) for i in window.issues_panel.issues]
    assert any(kind == "not read" and SKIPPED in text and "the file keeps them" in text
               for kind, text in shown), shown


def test_a_labelme_file_of_rectangles_only_says_nothing(make_window, tmp_path):
    window = make_window(_folder(tmp_path, [rect("cup", (3, 4), (20, 30))]))
    assert [b.label for b in window.doc.ann.boxes.values()] == ["cup"]
    assert "not read" not in window.statusBar().currentMessage()
    assert not any(i.kind == "not read" for i in window.issues_panel.issues)
