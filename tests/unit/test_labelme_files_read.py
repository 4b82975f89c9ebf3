"""labelme JSON is read: rectangles become boxes (corners in any order), other shapes are
counted and named in a note, never silently lost from the report."""

import json

from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import read_voc


def labelme_doc(shapes, image="a.png", size=(64, 48)) -> dict:
    return {"version": "5.4.1", "flags": {}, "shapes": shapes, "imagePath": image,
            "imageData": None, "imageWidth": size[0], "imageHeight": size[1]}


def rect(label, p, q) -> dict:
    return {"label": label, "points": [list(p), list(q)], "group_id": None,
            "shape_type": "rectangle", "flags": {}}


SHAPES = [rect("cup", (3.2, 4.0), (20.6, 30.0)), rect("plate", (50, 40), (30, 10)),
          {"label": "cup", "points": [[1, 1], [5, 1], [5, 5]], "shape_type": "polygon"},
          {"label": "spoon", "points": [[9, 9]], "shape_type": "point"},
          {"label": "fork", "points": [[1, 1], [2, 8]], "shape_type": "polygon"}]


def test_labelme_rectangles_convert_to_boxes_and_other_shapes_are_named(tmp_path, capsys):
    src = tmp_path / "labelme"
    src.mkdir()
    (src / "a.json").write_text(json.dumps(labelme_doc(SHAPES)))
    assert main(["convert", str(src), "--to", "voc", "-o", str(tmp_path / "voc")]) == 0
    said = capsys.readouterr().out
    assert "not rectangles not read (1 point, 2 polygon)" in said
    ann = read_voc(tmp_path / "voc" / "a.xml")
    assert [(b.label, b.rect) for b in ann.boxes.values()] == [
        ("cup", (3, 4, 21, 30)), ("plate", (30, 10, 50, 40))]
    assert (ann.filename, ann.width, ann.height) == ("a.png", 64, 48)


def test_a_folder_of_labelme_files_opens_with_their_boxes(tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (64, 48))
    (folder / "a.json").write_text(json.dumps(labelme_doc(SHAPES)))
    ann, path = Dataset(folder).load("a.png")
    assert path == str(folder / "a.json")
    assert [b.label for b in ann.boxes.values()] == ["cup", "plate"]
