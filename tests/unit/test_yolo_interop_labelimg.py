"""YOLO both ways against LabelImg's own yolo_io: what LabelImg writes converts to the boxes
LabelImg reads from it, and what we write is LabelImg's bytes and reads back in LabelImg."""

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation

yolo_io = pytest.importorskip("libs.yolo_io", reason="LabelImg is in the [interop] extra")
QImage = pytest.importorskip("PyQt5.QtGui").QImage

BOXES = [("red container", (10, 20, 110, 120)), ("schüssel", (150, 30, 250, 200)),
         ("red container", (0, 0, 399, 299)), ("robot manipulator", (301, 7, 333, 77))]


def _labelimg_reads(txt, image, classes_txt=None) -> list[tuple[str, tuple]]:
    reader = yolo_io.YoloReader(str(txt), QImage(str(image)),
                                None if classes_txt is None else str(classes_txt))
    return [(label, (pts[0][0], pts[0][1], pts[2][0], pts[2][1]))
            for label, pts, _c1, _c2, _d in reader.get_shapes()]


def _labelimg_writes(folder, boxes, classes: list[str]) -> None:
    writer = yolo_io.YOLOWriter("img", str(folder / "a"), [300, 400, 3])
    for label, (x0, y0, x1, y1) in boxes:
        writer.add_bnd_box(x0, y0, x1, y1, label, 0)
    writer.save(classes, str(folder / "a.txt"))


def test_labelimg_yolo_files_convert_to_the_boxes_labelimg_reads(tmp_path):
    src = tmp_path / "yolo"
    image = make_image(src / "a.png", (400, 300))
    _labelimg_writes(src, BOXES, [])
    theirs = _labelimg_reads(src / "a.txt", image)
    assert [lab for lab, _ in theirs] == [lab for lab, _ in BOXES]
    assert main(["convert", str(src), "--from", "yolo", "--to", "voc",
                 "-o", str(tmp_path / "voc")]) == 0
    ours = read_voc(tmp_path / "voc" / "a.xml")
    assert [(b.label, b.rect) for b in ours.boxes.values()] == theirs
    assert (ours.width, ours.height, ours.filename) == (400, 300, "a.png")


def test_our_yolo_files_are_labelimgs_bytes_and_labelimg_reads_our_boxes(tmp_path, capsys):
    src = tmp_path / "voc"
    src.mkdir()
    ann = ImageAnnotation(filename="a.png", width=400, height=300)
    for label, rect in BOXES:
        ann.add_box(label, rect)
    ann.add_relation(1, "left of", 2)
    write_voc(ann, src / "a.xml")
    out = tmp_path / "yolo"
    assert main(["convert", str(src), "--to", "yolo", "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert "1 relation(s) (YOLO holds boxes only)" in said  # said, not dropped silently
    theirs = tmp_path / "theirs"
    theirs.mkdir()
    _labelimg_writes(theirs, BOXES, [])
    assert (out / "a.txt").read_bytes() == (theirs / "a.txt").read_bytes()
    assert (out / "classes.txt").read_text() == (theirs / "classes.txt").read_text()
    image = make_image(out / "a.png", (400, 300))
    assert _labelimg_reads(out / "a.txt", image) == BOXES


def test_yolo_class_order_comes_from_the_classes_option(tmp_path):
    src = tmp_path / "voc"
    src.mkdir()
    ann = ImageAnnotation(filename="a.png", width=400, height=300)
    ann.add_box("cup", (10, 10, 50, 50))
    ann.add_box("plate", (60, 10, 90, 50))
    write_voc(ann, src / "a.xml")
    names = tmp_path / "names.txt"
    names.write_text("plate\nbowl\n")
    out = tmp_path / "yolo"
    assert main(["convert", str(src), "--to", "yolo", "--classes", str(names),
                 "-o", str(out)]) == 0
    assert (out / "classes.txt").read_text() == "plate\nbowl\ncup\n"  # new labels appended
    assert [line.split()[0] for line in (out / "a.txt").read_text().splitlines()] == ["2", "0"]
    image = make_image(out / "a.png", (400, 300))
    assert [lab for lab, _ in _labelimg_reads(out / "a.txt", image)] == ["cup", "plate"]
