"""export coco writes what pycocotools reads as our boxes (categories in the class file's
order, ids stable across runs), and import coco gives the same boxes, relations and robot
positions back."""

import json

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation, RobotPosition

coco_api = pytest.importorskip("pycocotools.coco", reason="pycocotools is in the [interop] extra")


def _folder(tmp_path):
    images = tmp_path / "images"
    a = ImageAnnotation(filename="f1.png", width=200, height=100, verified=True)
    a.add_box("plate", (10, 20, 60, 70), box_id=3)
    a.add_box("cup", (70, 10, 120, 50), box_id=7, difficult=True)
    a.add_box("a label of ours", (130, 5, 199, 99), box_id=8)
    a.add_relation(7, "left of", 3)
    a.add_relation(8, "right of", 7)
    a.robot_position = RobotPosition(0.5, -0.25, 0.125, frame="base_link",
                                     stamp_ns=1650000000003000000)
    b = ImageAnnotation(filename="f2.png", width=200, height=100)
    b.add_box("cup", (0, 0, 200, 100))
    for ann in (a, b):
        make_image(images / ann.filename, (200, 100))
        write_voc(ann, images / (ann.filename[:-4] + ".xml"))
    classes = tmp_path / "classes.txt"
    classes.write_text("cup\nbowl\nplate\n")
    return images, classes, {"f1.png": a, "f2.png": b}


def _export(images, classes, out) -> None:
    assert main(["export", "coco", str(images), "--classes", str(classes), "-o", str(out),
                 "--overwrite"]) == 0


def test_pycocotools_reads_our_boxes_with_categories_in_the_class_file_order(tmp_path):
    images, classes, anns = _folder(tmp_path)
    out = tmp_path / "coco.json"
    _export(images, classes, out)
    coco = coco_api.COCO(str(out))
    cats = coco.loadCats(coco.getCatIds())
    assert [(c["id"], c["name"]) for c in cats] == [
        (1, "cup"), (2, "bowl"), (3, "plate"), (4, "a label of ours")]  # unknown kept, last
    for img in coco.loadImgs(coco.getImgIds()):
        ann = anns[img["file_name"]]
        assert (img["width"], img["height"]) == (ann.width, ann.height)
        got = [(coco.loadCats(x["category_id"])[0]["name"], x["bbox"], x["area"])
               for x in coco.loadAnns(coco.getAnnIds(imgIds=img["id"]))]
        assert got == [(b.label, [b.xmin, b.ymin, b.width, b.height], b.width * b.height)
                       for b in ann.boxes.values()]
    doc = json.loads(out.read_text())
    assert doc["images"][0]["robot_position"] == {
        "x": 0.5, "y": -0.25, "z": 0.125, "frame": "base_link", "stamp_ns": 1650000000003000000}
    assert doc["images"][1]["robot_position"] is None
    names = {p["id"]: p["name"] for p in doc["predicates"]}
    by_ann = {x["id"]: x["attributes"]["box_id"] for x in doc["annotations"]}
    assert [(by_ann[r["subject_ann_id"]], names[r["predicate_id"]], by_ann[r["object_ann_id"]])
            for r in doc["relationships"]] == [(7, "left of", 3), (8, "right of", 7)]


def test_coco_export_ids_are_the_same_on_every_run(tmp_path):
    images, classes, _anns = _folder(tmp_path)
    _export(images, classes, tmp_path / "one.json")
    _export(images, classes, tmp_path / "two.json")
    assert (tmp_path / "one.json").read_bytes() == (tmp_path / "two.json").read_bytes()


def test_coco_import_gives_back_the_exported_boxes_relations_and_robot_positions(tmp_path):
    images, classes, anns = _folder(tmp_path)
    out = tmp_path / "coco.json"
    _export(images, classes, out)
    back = tmp_path / "back"
    assert main(["import", "coco", str(out), "-o", str(back)]) == 0
    for name, ann in anns.items():
        got = read_voc(back / (name[:-4] + ".xml"))
        assert (got.filename, got.width, got.height, got.verified) == (
            name, ann.width, ann.height, ann.verified)
        assert [(b.id, b.label, b.difficult) for b in got.boxes.values()] == [
            (b.id, b.label, b.difficult) for b in ann.boxes.values()]
        for mine, theirs in zip(got.boxes.values(), ann.boxes.values(), strict=True):
            assert all(abs(p - q) <= 0.5 for p, q in zip(mine.rect, theirs.rect, strict=True))
        assert [r.key for r in got.relations.values()] == [r.key for r in ann.relations.values()]
        assert got.robot_position == ann.robot_position
    assert main(["import", "coco", str(out), "-o", str(back)]) == 2  # nothing replaced


def test_a_foreign_coco_file_imports_its_boxes(tmp_path):
    """A COCO file of another tool (CVAT, fractional boxes, no relations) imports its boxes."""
    doc = {"images": [{"id": 5, "file_name": "x.jpg", "width": 64, "height": 48}],
           "annotations": [{"id": 9, "image_id": 5, "category_id": 2, "bbox": [1.4, 2.6, 10, 20],
                            "area": 200, "iscrowd": 0}],
           "categories": [{"id": 2, "name": "cup"}]}
    src = tmp_path / "theirs.json"
    src.write_text(json.dumps(doc))
    assert main(["import", "coco", str(src), "-o", str(tmp_path / "out")]) == 0
    got = read_voc(tmp_path / "out" / "x.xml")
    assert [(b.label, b.rect) for b in got.boxes.values()] == [("cup", (1, 3, 11, 23))]
