"""``propagate`` never replaces a label file that appeared after it looked at the frame: the
frame is reported as not written and the other writer's file stays as it was."""

from __future__ import annotations

from conftest import make_image

from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.propagate import propagate


def test_a_file_written_while_propagate_runs_is_left_alone_and_reported(tmp_path):
    images = tmp_path / "seq"
    for i in range(3):
        make_image(images / f"f{i}.png", (120, 80))
    source = ImageAnnotation(filename="f0.png", width=120, height=80)
    source.add_box("red container", (5, 5, 40, 40))
    source.add_box("orange container", (60, 5, 100, 40))
    write_voc(source, images / "f0.xml")
    theirs = ImageAnnotation(filename="f1.png", width=120, height=80)
    theirs.add_box("yellow container", (10, 10, 30, 30))
    dataset = Dataset(images)
    build = dataset.new_annotation

    def colleague_saves_f1_meanwhile(name: str) -> ImageAnnotation:
        if name == "f1.png":  # after propagate saw no file for f1, before it writes one
            write_voc(theirs, images / "f1.xml")
        return build(name)

    dataset.new_annotation = colleague_saves_f1_meanwhile  # type: ignore[method-assign]
    report = propagate(dataset)
    assert len(report.unreadable) == 1 and "f1.xml" in report.unreadable[0]
    assert "created by another program" in report.unreadable[0]
    assert "f1.png not filled" in report.unreadable[0]
    assert [c.ann.filename for c in report.filled] == ["f2.png"]
    assert [b.label for b in read_voc(images / "f1.xml").boxes.values()] == ["yellow container"]
    assert len(read_voc(images / "f2.xml").boxes) == 2  # the next frame is filled as before
