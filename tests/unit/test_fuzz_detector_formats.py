"""Malformed files of the detector and tool formats (YOLO, COCO, labelme) give one line
naming the file, exit 2 from the command, and change nothing: no output written, the sources
untouched."""

import json
import random

import pytest
from conftest import make_image
from fuzz_corpus import (
    SEED,
    YOLO_GOOD,
    coco_bad_items,
    coco_family,
    labelme_family,
    mutate,
    tree_digest,
    yolo_classes_family,
    yolo_family,
)

from labelimg_rel.cli import main
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.formats.yolo import parse_classes, parse_yolo

CLASSES = ["cup", "plate"]


def _yolo_folder(root, data: bytes, classes: bytes = b"cup\nplate\n"):
    folder = root / "yolo"
    make_image(folder / "a.png", (64, 48))
    (folder / "a.txt").write_bytes(data)
    (folder / "classes.txt").write_bytes(classes)
    return folder


def _refused_whole(tmp_path, capsys, folder, name: str) -> None:
    before = tree_digest(tmp_path)
    out = tmp_path / "out"
    assert main(["convert", str(folder), "--from", "yolo", "--to", "voc", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert any(name in line for line in err), err
    assert err[-1].startswith("labelimg-rel: ")
    assert not out.exists() or not any(out.iterdir())  # nothing half-written
    assert tree_digest(tmp_path, (out,)) == before


@pytest.mark.parametrize("case", sorted(yolo_family(random.Random(SEED))))
def test_a_malformed_yolo_file_is_refused_in_one_line_and_nothing_is_written(
        tmp_path, capsys, case):
    data = yolo_family(random.Random(SEED))[case]
    with pytest.raises(AnnotationFileError) as exc:
        parse_yolo(data, "a.txt", CLASSES, 64, 48, "a.png")
    assert "\n" not in str(exc.value) and str(exc.value).startswith("a.txt: ")
    _refused_whole(tmp_path, capsys, _yolo_folder(tmp_path, data), "a.txt")


@pytest.mark.parametrize("case", sorted(yolo_classes_family()))
def test_a_malformed_classes_file_is_refused_in_one_line(tmp_path, capsys, case):
    data = yolo_classes_family()[case]
    with pytest.raises(AnnotationFileError) as exc:
        parse_classes(data, "classes.txt")
    assert "\n" not in str(exc.value)
    _refused_whole(tmp_path, capsys, _yolo_folder(tmp_path, YOLO_GOOD, data), "classes.txt")


def test_mutated_yolo_files_read_as_boxes_inside_the_image_or_fail_in_one_line():
    for data in mutate(random.Random(SEED), YOLO_GOOD, 300):
        try:
            ann = parse_yolo(data, "a.txt", CLASSES, 64, 48, "a.png")
        except AnnotationFileError as exc:
            assert "\n" not in str(exc)
            continue
        for box in ann.boxes.values():
            assert 0 <= box.xmin < box.xmax <= 64 and 0 <= box.ymin < box.ymax <= 48
            assert box.label in CLASSES


@pytest.mark.parametrize("case", sorted(coco_family()))
def test_a_file_that_is_no_coco_document_is_refused_in_one_line_and_nothing_is_written(
        tmp_path, capsys, case):
    src = tmp_path / "in.json"
    src.write_bytes(coco_family()[case])
    before = tree_digest(tmp_path)
    out = tmp_path / "out"
    assert main(["import", "coco", str(src), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(src) in err[0], err
    assert not out.exists() or not any(out.iterdir())
    assert tree_digest(tmp_path, (out,)) == before


@pytest.mark.parametrize("case", sorted(coco_bad_items()))
def test_a_bad_coco_item_is_named_and_skipped_and_the_rest_imported(tmp_path, capsys, case):
    src = tmp_path / "in.json"
    src.write_text(json.dumps(coco_bad_items()[case]))
    out = tmp_path / "out"
    assert main(["import", "coco", str(src), "-o", str(out)]) == 1
    said = capsys.readouterr().out.splitlines()
    assert sum(line.startswith(("skipped: ", "dangling: ")) for line in said) == 1, said
    assert [p.name for p in out.iterdir() if not p.name.startswith(".")] == ["a.xml"]
    assert [b.rect for b in read_voc(out / "a.xml").boxes.values()] == [(30, 2, 40, 22)]


@pytest.mark.parametrize("case", sorted(labelme_family()))
def test_a_malformed_labelme_file_is_refused_in_one_line_and_nothing_is_written(
        tmp_path, capsys, case):
    src = tmp_path / "labelme"
    src.mkdir()
    (src / "a.json").write_bytes(labelme_family()[case])
    before = tree_digest(tmp_path)
    out = tmp_path / "out"
    assert main(["convert", str(src), "--to", "voc", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith(f"error: {src / 'a.json'}: ") and len(err) == 2, err
    assert not out.exists() or not any(p for p in out.iterdir() if not p.name.startswith("."))
    assert tree_digest(tmp_path, (out,)) == before
