"""A folder saved as YOLO (the window's per-folder format, core side): LabelImg's ``.txt`` and
``classes.txt`` in step (its order kept, new labels appended); what YOLO cannot hold is kept
in the history as ``<stem>.xml`` before the ``.txt`` is written, never dropped silently; a
save that could not keep it, a corrupt class list or a changed file writes nothing."""

import os

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import AnnotationFileError, ConflictError, RefusedError
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.history import versions
from labelimg_rel.model import ImageAnnotation


def _folder(tmp_path, classes: str | None = "plate\nbowl\n"):
    images = tmp_path / "images"
    for name in ("a.png", "b.png"):
        make_image(images / name, (200, 100))
    if classes is not None:
        (images / "classes.txt").write_text(classes)
    return images


def _frame(relations: bool) -> ImageAnnotation:
    ann = ImageAnnotation(filename="a.png", width=200, height=100)
    ann.add_box("cup", (10, 20, 60, 70))
    ann.add_box("plate", (100, 10, 150, 90))
    if relations:
        ann.add_relation(1, "left of", 2)
    return ann


def _tree(folder) -> dict[str, bytes]:
    return {n: (folder / n).read_bytes() for n in sorted(os.listdir(folder))
            if not n.startswith(".")}


def test_yolo_save_writes_labelimg_lines_and_appends_new_labels_to_classes(tmp_path):
    images = _folder(tmp_path)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    assert ds.save("a.png", _frame(relations=False)) == str(images / "a.txt")
    assert (images / "classes.txt").read_text() == "plate\nbowl\ncup\n"  # order kept
    assert (images / "a.txt").read_text() == ("2 0.175000 0.450000 0.250000 0.500000\n"
                                              "0 0.625000 0.500000 0.250000 0.800000\n")
    assert not (images / "a.xml").exists()
    assert versions(str(images / "a.xml")) == []  # nothing lost, nothing kept aside
    back, path = ds.load("a.png")
    assert path == str(images / "a.txt")
    assert [(b.label, b.rect) for b in back.boxes.values()] == [
        ("cup", (10, 20, 60, 70)), ("plate", (100, 10, 150, 90))]


def test_yolo_save_starts_a_class_list_where_there_is_none(tmp_path):
    images = _folder(tmp_path, classes=None)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    ds.save("a.png", _frame(relations=False))
    assert (images / "classes.txt").read_text() == "cup\nplate\n"
    assert [b.label for b in ds.load("a.png")[0].boxes.values()] == ["cup", "plate"]


def test_yolo_save_keeps_the_relations_in_the_history_and_restore_brings_them_back(
        tmp_path, capsys):
    images = _folder(tmp_path)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    ann = _frame(relations=True)
    ann.verified = True
    ds.save("a.png", ann)
    losses = ds.new_warnings("a.png", ann)
    assert losses == ["1 relation(s)", "the verified flag", "kept in the history as a.xml"]
    assert len((images / "a.txt").read_text().splitlines()) == 2
    kept = versions(str(images / "a.xml"))
    assert [(v.writer, v.boxes, v.relations) for v in kept] == [("window", 2, 1)]
    assert not (images / "a.xml").exists()
    assert main(["history", str(images / "a.xml"), "--restore", str(kept[0].index)]) == 0
    back = read_voc(images / "a.xml")
    assert [(r.subject_id, r.predicate, r.object_id) for r in back.relations.values()] == [
        (1, "left of", 2)]
    assert back.verified


def test_yolo_save_says_nothing_when_the_txt_holds_everything(tmp_path):
    images = _folder(tmp_path)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    ds.save("a.png", _frame(relations=False))
    assert ds.new_warnings("a.png", _frame(relations=False)) == []


def test_yolo_save_with_the_history_off_refuses_to_drop_relations(tmp_path, monkeypatch):
    monkeypatch.setenv("LABELIMG_REL_HISTORY_VERSIONS", "0")
    images = _folder(tmp_path)
    before = _tree(images)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    with pytest.raises(RefusedError, match="history is off"):
        ds.save("a.png", _frame(relations=True))
    assert _tree(images) == before  # no .txt, classes.txt unchanged
    ds.save("a.png", _frame(relations=False))  # boxes alone lose nothing: saved
    assert (images / "a.txt").exists()


def test_yolo_save_over_a_corrupt_class_list_writes_nothing(tmp_path):
    images = _folder(tmp_path, classes="plate\n\nplate\n")
    before = _tree(images)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    with pytest.raises(AnnotationFileError, match="classes.txt"):
        ds.save("a.png", _frame(relations=False))
    assert _tree(images) == before


def test_yolo_save_over_a_changed_file_is_a_conflict_that_changes_nothing(tmp_path):
    images = _folder(tmp_path)
    ds = Dataset(images, save_format="yolo")
    ds.load("a.png")
    (images / "a.txt").write_text("0 0.5 0.5 0.2 0.2\n")  # LabelImg saved meanwhile
    before = _tree(images)
    with pytest.raises(ConflictError):
        ds.save("a.png", _frame(relations=True))
    assert _tree(images) == before
    assert versions(str(images / "a.xml")) == []


def test_a_yolo_folder_reads_its_txt_before_an_older_xml(tmp_path):
    images = _folder(tmp_path)
    ds = Dataset(images, save_format="voc")
    ds.load("a.png")
    ds.save("a.png", _frame(relations=True))  # an XML from before the switch
    yolo = Dataset(images, save_format="yolo")
    assert yolo.load("a.png")[1] == str(images / "a.xml")  # no .txt yet: the XML is shown
    yolo.save("a.png", _frame(relations=False))
    assert yolo.load("a.png")[1] == str(images / "a.txt")  # the save is what is read next


def test_a_yolo_save_dir_starts_from_the_image_folders_class_list(tmp_path):
    images = _folder(tmp_path, classes="plate\nbowl\n")  # LabelImg's list beside the images
    out = tmp_path / "labels"
    out.mkdir()
    ds = Dataset(images, out, save_format="yolo")
    ds.load("a.png")
    assert ds.save("a.png", _frame(relations=False)) == str(out / "a.txt")
    assert (out / "classes.txt").read_text() == "plate\nbowl\ncup\n"
    assert (images / "classes.txt").read_text() == "plate\nbowl\n"  # the source untouched
    assert [b.label for b in ds.load("a.png")[0].boxes.values()] == ["cup", "plate"]
