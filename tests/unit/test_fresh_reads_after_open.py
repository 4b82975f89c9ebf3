"""A label file written after the folder was opened is read when its image is opened, and a
save onto a file the dataset did not load (created, changed or deleted since) is a conflict."""

from __future__ import annotations

import pytest
from conftest import make_image

from labelimg_rel.dataset import Dataset, Status
from labelimg_rel.errors import ConflictError
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation


def _four_boxes_twelve_relations(name: str = "b.png") -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=200, height=100)
    for k in range(4):
        ann.add_box(f"obj{k}", (10 + 40 * k, 10, 40 + 40 * k, 40))
    for s in range(1, 5):
        for o in range(1, 5):
            if s != o:
                ann.add_relation(s, "left of" if s < o else "right of", o)
    return ann


@pytest.fixture
def folder(tmp_path):
    for name in ("a.png", "b.png"):
        make_image(tmp_path / "img" / name, (200, 100))
    return tmp_path / "img"


def test_a_file_written_after_the_folder_was_opened_is_read_when_its_image_opens(folder):
    dataset = Dataset(folder)
    assert dataset.annotation_path("b.png") is None
    assert dataset.quick_info("b.png").status is Status.NONE
    write_voc(_four_boxes_twelve_relations(), folder / "b.xml")  # from outside, after opening
    assert dataset.annotation_path("b.png") == str(folder / "b.xml")
    info = dataset.quick_info("b.png")
    assert (info.status, info.boxes, info.relations) == (Status.ANNOTATED, 4, 12)
    assert dataset.info("b.png").relations == 12
    ann, path = dataset.load("b.png")
    assert path == str(folder / "b.xml") and len(ann.relations) == 12


def test_saving_over_a_file_that_appeared_since_the_image_was_opened_is_a_conflict(folder):
    dataset = Dataset(folder)
    ann, path = dataset.load("b.png")
    assert ann is None and path is None
    write_voc(_four_boxes_twelve_relations(), folder / "b.xml")
    mine = dataset.new_annotation("b.png")
    mine.add_box("cup", (1, 1, 20, 20))
    with pytest.raises(ConflictError, match="created by another program"):
        dataset.save("b.png", mine)
    assert len(read_voc(folder / "b.xml").relations) == 12  # theirs stays whole


def test_saving_over_a_file_deleted_since_it_was_read_is_a_conflict(folder):
    write_voc(_four_boxes_twelve_relations(), folder / "b.xml")
    dataset = Dataset(folder)
    ann, _ = dataset.load("b.png")
    (folder / "b.xml").unlink()
    with pytest.raises(ConflictError, match="deleted"):
        dataset.save("b.png", ann)
    assert not (folder / "b.xml").exists()
    dataset.save("b.png", ann, force=True)  # the user chose to write it again
    assert len(read_voc(folder / "b.xml").relations) == 12


def test_a_save_after_a_fresh_load_replaces_without_question(folder):
    dataset = Dataset(folder)
    dataset.load("b.png")
    write_voc(_four_boxes_twelve_relations(), folder / "b.xml")
    ann, _ = dataset.load("b.png")  # opened again: now the window has seen their file
    ann.remove_relation(1)
    dataset.save("b.png", ann)
    assert len(read_voc(folder / "b.xml").relations) == 11
