"""A reference JSON is read for an image only through the entry that names that image: A.json
holding only B.jpg's entry is no annotation of A (with a note naming what it holds), for the
dataset, ``check``, ``convert`` and ``export vg``. And reference-format saves write back the
fractional coordinates they read for boxes the user did not change."""

from __future__ import annotations

import json

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset, Status
from labelimg_rel.dataset_listing import load_annotation
from labelimg_rel.errors import NoEntryError


def _entry(image: str, boxes: int = 4) -> dict:
    return {"image": image, "annotations": [
        {"label": f"obj{k}", "coordinates": {"x": 20.25 + 40 * k, "y": 30.5, "width": 20.5,
                                             "height": 15.75}} for k in range(boxes)],
        "predicates": [{"ID": str(k + 1), "subject_label": f"obj{k}",
                        "object_label": f"obj{k + 1}", "predicate": "left of"}
                       for k in range(boxes - 1)]}


@pytest.fixture
def folder(tmp_path):
    images = tmp_path / "img"
    for name in ("A.jpg", "B.jpg"):
        make_image(images / name, (200, 100))
    (images / "A.json").write_text(json.dumps([_entry("B.jpg")]))
    return images


def test_a_file_holding_only_another_images_entry_is_no_annotation(folder):
    dataset = Dataset(folder, save_format="reference")
    ann, path = dataset.load("A.jpg")
    assert ann is None and path == str(folder / "A.json")
    assert "holds no entry for 'A.jpg'" in dataset.notes["A.jpg"]
    assert "'B.jpg'" in dataset.notes["A.jpg"]
    info = dataset.info("A.jpg")
    assert info.status is Status.NONE and info.boxes == 0 and "'B.jpg'" in info.note
    with pytest.raises(NoEntryError) as err:
        load_annotation(folder / "A.json", [str(folder)])
    assert err.value.entries == ["B.jpg"]


def test_check_lists_it_and_convert_and_export_give_a_nothing_of_b(folder, tmp_path, capsys):
    assert main(["check", str(folder)]) == 1
    out = capsys.readouterr().out
    assert "A.json: no_entry: " in out and "'B.jpg'" in out
    out_dir = tmp_path / "voc"
    assert main(["convert", str(folder), "--to", "voc", "-o", str(out_dir),
                 "--images", str(folder)]) == 2
    assert "holds no entry" in capsys.readouterr().err
    assert not (out_dir / "A.xml").exists()
    vg = tmp_path / "vg"
    assert main(["export", "vg", str(folder), "-o", str(vg), "--format", "reference"]) == 0
    assert json.loads((vg / "objects.json").read_text()) == []


def test_saving_a_keeps_bs_entry_and_adds_as_own(folder):
    dataset = Dataset(folder, save_format="reference")
    dataset.load("A.jpg")
    ann = dataset.new_annotation("A.jpg")
    ann.add_box("cup", (10, 10, 50, 50))
    dataset.save("A.jpg", ann)
    entries = json.loads((folder / "A.json").read_text())
    assert [e["image"] for e in entries] == ["B.jpg", "A.jpg"]
    assert entries[0] == _entry("B.jpg")
    assert len(dataset.load("A.jpg")[0].boxes) == 1


def test_reference_saves_keep_fractional_coordinates_of_boxes_left_alone(tmp_path):
    images = tmp_path / "img"
    make_image(images / "B.jpg", (200, 100))
    (images / "B.json").write_text(json.dumps([_entry("B.jpg")]))
    dataset = Dataset(images, save_format="reference")
    ann, _ = dataset.load("B.jpg")
    ann.set_box_rect(2, (100, 20, 130, 45))  # the user moves one box
    dataset.save("B.jpg", ann)
    saved = json.loads((images / "B.json").read_text())[0]["annotations"]
    original = _entry("B.jpg")["annotations"]
    assert [saved[i] for i in (0, 2, 3)] == [original[i] for i in (0, 2, 3)]  # as read
    assert saved[1]["coordinates"] == {"x": 115.0, "y": 32.5, "width": 30, "height": 25}
    notes = dataset.new_warnings("B.jpg", ann)
    assert any("fractional coordinates" in n and "#2" in n and "whole pixels" in n
               for n in notes), notes


def test_saving_a_reference_file_as_voc_says_the_boxes_were_rounded(tmp_path, capsys):
    images = tmp_path / "img"
    make_image(images / "B.jpg", (200, 100))
    (images / "B.json").write_text(json.dumps([_entry("B.jpg")]))
    dataset = Dataset(images)
    ann, _ = dataset.load("B.jpg")
    notes = dataset.new_warnings("B.jpg", ann)
    assert notes and "4 box(es) had fractional coordinates" in notes[0] and "rounded" in notes[0]
    assert main(["convert", str(images), "--to", "voc", "-o", str(tmp_path / "voc"),
                 "--images", str(images)]) == 0
    assert "4 box(es) had fractional coordinates" in capsys.readouterr().out
