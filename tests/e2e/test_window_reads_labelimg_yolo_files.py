"""The window reads a folder's LabelImg YOLO files (written by LabelImg's own YOLOWriter) when
no VOC or reference file exists for the image, as LabelImg does; a save writes the VOC file
(relations kept) and leaves the YOLO file as it was."""

import pytest
from conftest import make_image
from gui_helpers import click_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation

yolo_io = pytest.importorskip("libs.yolo_io", reason="LabelImg is in the [interop] extra")


def _labelimg_yolo(folder) -> None:
    writer = yolo_io.YOLOWriter("img", str(folder / "a"), [300, 400, 3])
    writer.add_bnd_box(10, 20, 110, 120, "red container", 0)
    writer.add_bnd_box(150, 30, 250, 200, "schüssel", 0)
    writer.save([], str(folder / "a.txt"))


def test_labelimg_yolo_boxes_open_and_a_relation_saves_as_voc(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    _labelimg_yolo(folder)
    theirs = (folder / "a.txt").read_bytes()
    window = make_window(folder)
    assert [(b.label, b.rect) for b in window.doc.ann.boxes.values()] == [
        ("red container", (10, 20, 110, 120)), ("schüssel", (150, 30, 250, 200))]
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # left of
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = read_voc(folder / "a.xml")
    assert [(b.label, b.rect) for b in saved.boxes.values()] == [
        ("red container", (10, 20, 110, 120)), ("schüssel", (150, 30, 250, 200))]
    assert (1, "left of", 2) in [r.key for r in saved.relations.values()]
    assert (folder / "a.txt").read_bytes() == theirs


def test_a_voc_file_wins_over_the_yolo_file(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    _labelimg_yolo(folder)
    ann = ImageAnnotation(filename="a.png", width=400, height=300)
    ann.add_box("plate", (5, 5, 50, 50))
    write_voc(ann, folder / "a.xml")
    window = make_window(folder)
    assert [b.label for b in window.doc.ann.boxes.values()] == ["plate"]
