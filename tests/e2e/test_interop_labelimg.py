"""LabelImg's own files, written by its PascalVocWriter, open, gain relations and save so that
LabelImg's PascalVocReader still reads every box as it wrote it, with nothing of its dropped."""

import pytest
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import click_box, key

pascal_voc_io = pytest.importorskip("libs.pascal_voc_io",
                                    reason="LabelImg is in the [interop] extra")


def _labelimg_file(folder) -> None:
    writer = pascal_voc_io.PascalVocWriter("img", "a.png", [300, 400, 3],
                                           local_img_path=str(folder / "a.png"))
    writer.verified = True
    writer.add_bnd_box(10, 20, 110, 120, "red container", 0)
    writer.add_bnd_box(150, 30, 250, 200, "schüssel", 1)  # a label of their own, difficult
    writer.save(str(folder / "a.xml"))


def _shapes(path) -> list:
    reader = pascal_voc_io.PascalVocReader(str(path))
    return [(label, points, difficult) for label, points, _c1, _c2, difficult
            in reader.get_shapes()]


def test_a_labelimg_file_gains_a_relation_and_labelimg_still_reads_it(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    _labelimg_file(folder)
    theirs = _shapes(folder / "a.xml")
    assert len(theirs) == 2
    window = make_window(folder)
    ann = window.doc.ann
    assert [(b.label, b.rect, b.difficult) for b in ann.boxes.values()] == [
        ("red container", (10, 20, 110, 120), False), ("schüssel", (150, 30, 250, 200), True)]
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # left of
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = folder / "a.xml"
    assert _shapes(saved) == theirs  # LabelImg reads the same boxes back
    assert pascal_voc_io.PascalVocReader(str(saved)).verified is True
    text = saved.read_text(encoding="utf-8")
    for kept in ("<database>Unknown</database>", "<segmented>0</segmented>",
                 "<pose>Unspecified</pose>"):
        assert kept in text  # their elements survive our save
    assert [r.key for r in read_voc(saved).relations.values()][0] == (1, "left of", 2)


def test_labelimg_reads_every_box_of_ours(tmp_path):
    ann = ImageAnnotation(filename="a.png", width=400, height=300, verified=True)
    ann.add_box("red container", (10, 20, 110, 120))
    ann.add_box("robot manipulator", (150, 30, 250, 200), difficult=True)
    ann.add_relation(2, "right of", 1)
    write_voc(ann, tmp_path / "a.xml")
    assert _shapes(tmp_path / "a.xml") == [
        ("red container", [(10, 20), (110, 20), (110, 120), (10, 120)], False),
        ("robot manipulator", [(150, 30), (250, 30), (250, 200), (150, 200)], True)]
    assert pascal_voc_io.PascalVocReader(str(tmp_path / "a.xml")).verified is True
