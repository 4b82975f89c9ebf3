"""Every reader meets the malformed YOLO and labelme files (tests/fuzz_corpus.py families) as it
meets a malformed VOC file: ``check``, ``stats``, ``export vg``, ``export coco`` and ``suggest
--write`` name each bad file in one line and go on with the good ones; none of them changes a
file of the folder. Mutated labelme and COCO bytes read or fail in one line, never a crash."""

import json
import random

import pytest
from fuzz_corpus import (
    LABELME_GOOD,
    SEED,
    coco_doc,
    detector_folder,
    mutate,
    tree_digest,
)

from labelimg_rel.annotation_bytes import parse_annotation_bytes
from labelimg_rel.cli import main
from labelimg_rel.errors import AnnotationFileError, NoEntryError
from labelimg_rel.formats.coco import parse_coco

RUNS = {
    "check": lambda f, o: ["check", f],
    "stats": lambda f, o: ["stats", f],
    "export-vg": lambda f, o: ["export", "vg", f, "-o", o],
    "export-coco": lambda f, o: ["export", "coco", f, "-o", o / "coco.json"],
    "suggest-write": lambda f, o: ["suggest", f, "--write"],
}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return detector_folder(tmp_path_factory.mktemp("det"))


def _lines_naming(text: str, name: str) -> list[str]:
    return [line for line in text.splitlines() if name in line]


@pytest.mark.parametrize("run", sorted(RUNS))
def test_every_reader_names_each_bad_detector_file_and_changes_nothing(
        folder, run, tmp_path, capsys):
    root, bad = folder
    out = tmp_path / "out"
    out.mkdir()
    before = tree_digest(root, (root / ".labelimg-rel",))
    code = main([str(a) for a in RUNS[run](root, out)])
    said = capsys.readouterr()
    assert code in (0, 1), (code, said.err[-500:])
    text = said.out + said.err
    if run != "stats":  # stats counts the unreadable files; the others name each
        for name in sorted(bad):
            found = _lines_naming(text, name)
            assert len(found) == 1, (name, found)
    after = tree_digest(root, (root / ".labelimg-rel",))
    changed = sorted(k for k in before.keys() | after.keys() if before.get(k) != after.get(k))
    assert all(k.endswith(".xml") and k.startswith("good_") for k in changed), changed


def test_the_good_detector_files_are_read_beside_the_bad_ones(folder, tmp_path, capsys):
    root, _bad = folder
    out = tmp_path / "coco.json"
    assert main(["export", "coco", str(root), "-o", str(out)]) == 1
    names = {img["file_name"] for img in json.loads(out.read_text())["images"]}
    assert names == {"good_yolo.png", "good_labelme.png"}


def test_mutated_labelme_files_read_or_fail_in_one_line():
    for data in mutate(random.Random(SEED), LABELME_GOOD, 300):
        try:
            ann = parse_annotation_bytes(data, "a.json", [], "good_labelme.png")
        except (AnnotationFileError, NoEntryError) as exc:
            assert "\n" not in str(exc) and str(exc).startswith("a.json")
            continue
        for box in ann.boxes.values():
            assert box.xmin < box.xmax and box.ymin < box.ymax


def test_mutated_coco_files_read_or_fail_in_one_line():
    good = json.dumps(coco_doc(predicates=[{"id": 1, "name": "on"}], relationships=[
        {"id": 1, "image_id": 1, "subject_ann_id": 1, "predicate_id": 1,
         "object_ann_id": 1}])).encode()
    for data in mutate(random.Random(SEED), good, 300):
        try:
            anns, report = parse_coco(data, "in.json")
        except AnnotationFileError as exc:
            assert "\n" not in str(exc) and str(exc).startswith("in.json")
            continue
        assert all("\n" not in line for line in report.skipped + report.dropped)
        for ann in anns:
            for box in ann.boxes.values():
                assert 0 <= box.xmin < box.xmax <= ann.width
