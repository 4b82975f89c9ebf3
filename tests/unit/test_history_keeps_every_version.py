"""Every annotation file a writer of ours writes, and the bytes it replaces, are kept in the save
dir's history with who wrote them; the bounds hold; ``history FILE`` lists them and
``--restore N`` puts one back (itself kept)."""

from __future__ import annotations

import json
import os

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.history import (
    HistoryLimits,
    history_root,
    parse_version,
    read_version,
    restore_version,
    set_limits,
    versions,
)
from labelimg_rel.model import ImageAnnotation


def _ann(name: str, boxes: int = 2, relate: bool = True) -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=200, height=100)
    for k in range(boxes):
        ann.add_box("cup" if k % 2 else "bowl", (5 + 45 * k, 5, 40 + 45 * k, 50))
    if relate and boxes > 1:
        ann.add_relation(1, "left of", 2)
    return ann


@pytest.fixture
def folders(tmp_path):
    images, labels = tmp_path / "img", tmp_path / "labels"
    for i in range(3):
        make_image(images / f"f{i}.png", (200, 100))
    labels.mkdir()
    return images, labels


def test_window_saves_and_replaced_outside_bytes_are_kept_in_the_save_dir(folders):
    images, labels = folders
    write_voc(_ann("f0.png", relate=False), labels / "f0.xml")  # a file from before, not ours
    dataset = Dataset(images, labels)
    ann, _ = dataset.load("f0.png")
    ann.add_relation(1, "left of", 2)
    dataset.save("f0.png", ann)
    kept = versions(str(labels / "f0.xml"))
    assert [(v.writer, v.boxes, v.relations) for v in kept] == [
        ("window", 2, 1), ("outside", 2, 0)]
    assert kept[0].index == 2 and kept[1].index == 1
    assert read_version(str(labels / "f0.xml"), 2) == (labels / "f0.xml").read_bytes()
    assert os.path.isdir(history_root(str(labels)))
    assert not os.path.exists(images / ".labelimg-rel")  # never in the image folder
    ann.add_box("plate", (150, 60, 190, 95))
    dataset.save("f0.png", ann)  # our own last version is not kept twice
    assert [v.writer for v in versions(str(labels / "f0.xml"))] == [
        "window", "window", "outside"]


def test_every_command_that_writes_is_named_in_the_history(folders, tmp_path, capsys):
    images, labels = folders
    write_voc(_ann("f0.png", boxes=3, relate=False), labels / "f0.xml")
    assert main(["suggest", str(images), "--save-dir", str(labels), "--write"]) == 0
    assert versions(str(labels / "f0.xml"))[0].writer == "suggest"
    assert main(["propagate", str(images), "--save-dir", str(labels)]) == 0
    assert versions(str(labels / "f1.xml"))[0].writer == "propagate"
    out = tmp_path / "converted"
    assert main(["convert", str(labels), "--to", "voc", "-o", str(out)]) == 0
    assert versions(str(out / "f0.xml"))[0].writer == "convert"
    vg = tmp_path / "vg"
    assert main(["export", "vg", str(images), "--save-dir", str(labels), "-o", str(vg)]) == 0
    back = tmp_path / "back"
    assert main(["import", "vg", str(vg), "-o", str(back)]) == 0
    assert versions(str(back / "f0.xml"))[0].writer == "import"
    restore_version(str(labels / "f0.xml"), 1)
    assert [v.writer for v in versions(str(labels / "f0.xml"))][:2] == ["restore", "suggest"]
    capsys.readouterr()


def test_the_count_and_size_bounds_prune_oldest_first(folders):
    images, labels = folders
    set_limits(str(labels), HistoryLimits(max_versions=3))
    dataset = Dataset(images, labels)
    for k in range(1, 7):
        ann, _ = dataset.load("f0.png")
        ann = ann or dataset.new_annotation("f0.png")
        ann.add_box("cup", (k, 1, k + 20, 30))
        dataset.save("f0.png", ann)
    kept = versions(str(labels / "f0.xml"))
    assert [v.index for v in kept] == [6, 5, 4] and [v.boxes for v in kept] == [6, 5, 4]
    size = kept[0].size
    set_limits(str(labels), HistoryLimits(max_versions=3, max_bytes=size * 2))
    assert [v.index for v in versions(str(labels / "f0.xml"))] == [6, 5]
    set_limits(str(labels), HistoryLimits(max_versions=3, max_bytes=1))  # the newest stays
    assert [v.index for v in versions(str(labels / "f0.xml"))] == [6]


def test_the_environment_turns_the_history_off(folders, monkeypatch):
    images, labels = folders
    monkeypatch.setenv("LABELIMG_REL_HISTORY_VERSIONS", "0")
    dataset = Dataset(images, labels)
    dataset.save("f0.png", _ann("f0.png"))
    assert versions(str(labels / "f0.xml")) == []


def test_history_lists_versions_and_restore_puts_one_back(folders, capsys):
    images, labels = folders
    dataset = Dataset(images, labels)
    dataset.save("f0.png", _ann("f0.png", boxes=4))
    ann, _ = dataset.load("f0.png")
    ann.remove_box(4)
    ann.remove_box(3)
    dataset.save("f0.png", ann)
    capsys.readouterr()
    target = str(labels / "f0.xml")
    assert main(["history", target]) == 0
    table = capsys.readouterr().out.splitlines()
    assert table[0].split() == ["#", "time", "writer", "boxes", "relations"]
    assert [ln.split()[0] for ln in table[1:]] == ["2", "1"]
    assert table[1].split()[3:] == ["window", "2", "1"]
    assert table[2].split()[3:] == ["window", "4", "1"]
    assert main(["history", target, "--restore", "1"]) == 0
    assert len(read_voc(target).boxes) == 4
    assert versions(target)[0].writer == "restore"
    assert len(parse_version(target, 2).boxes) == 2
    assert main(["history", target, "--restore", "9"]) == 2
    assert "no kept version #9" in capsys.readouterr().err


def test_history_keep_sets_the_folders_bound_for_every_writer(folders, capsys):
    images, labels = folders
    assert main(["history", str(labels), "--keep", "2", "--max-mb", "5"]) == 0
    settings = json.loads((labels / ".labelimg-rel" / "history.json").read_text())
    assert settings == {"max_versions": 2, "max_mb": 5.0}
    dataset = Dataset(images, labels)
    for k in range(4):
        dataset.save("f0.png", _ann("f0.png", boxes=k + 1), force=True)
    assert len(versions(str(labels / "f0.xml"))) == 2
    capsys.readouterr()


def test_writers_keep_the_folders_history_within_its_size_bound(folders):
    images, labels = folders
    dataset = Dataset(images, labels)
    dataset.save("f0.png", _ann("f0.png", boxes=3))
    size = versions(str(labels / "f0.xml"))[0].size
    set_limits(str(labels), HistoryLimits(max_versions=100, max_bytes=size * 4))
    for k in range(12):
        name = f"f{k % 3}.png"
        dataset.load(name)
        dataset.save(name, _ann(name, boxes=3 + k % 2))
    kept = [v for n in ("f0", "f1", "f2") for v in versions(str(labels / f"{n}.xml"))]
    assert sum(v.size for v in kept) <= size * 4 + 3 * 40  # a few bytes more per box count
    assert len(kept) >= 3 and all(versions(str(labels / f"{n}.xml"))  # each keeps its newest
                                  for n in ("f0", "f1", "f2"))
