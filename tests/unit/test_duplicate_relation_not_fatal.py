"""A repeated identical relation no longer drops its frame from ``export vg``: it is exported
once, counted and listed (``duplicate relation ... kept once``); ``check`` reports it, and one
call (``remove_duplicate_relations``, the window's one action) rewrites the file without it."""

from __future__ import annotations

import json

import pytest
from conftest import make_image

from labelimg_rel import export
from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import read_voc, to_voc_bytes
from labelimg_rel.history import versions
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.repairs import remove_duplicate_relations

REL = ("<relation><id>{rid}</id><subject_id>1</subject_id><predicate>left of</predicate>"
       "<object_id>2</object_id></relation>")


@pytest.fixture
def folder(tmp_path):
    images = tmp_path / "img"
    for i in range(3):
        name = f"f{i}.png"
        make_image(images / name, (120, 80))
        ann = ImageAnnotation(filename=name, width=120, height=80)
        ann.add_box("red container", (5, 5, 40, 40))
        ann.add_box("orange container", (60, 5, 100, 40))
        ann.add_relation(1, "left of", 2)
        xml = to_voc_bytes(ann).decode()
        if i == 1:  # the same triple once more, under its own id
            xml = xml.replace("</annotation>", REL.format(rid=7) + "</annotation>")
        (images / f"f{i}.xml").write_text(xml)
    return images


def test_a_repeated_triple_is_exported_once_and_its_frame_stays(folder, tmp_path, capsys):
    assert main(["export", "vg", str(folder), "-o", str(tmp_path / "vg")]) == 0
    out = capsys.readouterr().out
    assert "duplicate relation <red container #1, left of, orange container #2> kept once" in out
    assert "f1.xml" in out and "1 repeated identical relation(s) exported once" in out
    graphs = json.loads((tmp_path / "vg" / "scene_graphs.json").read_text())
    assert [len(g["relationships"]) for g in graphs] == [1, 1, 1]


def test_the_worker_processes_keep_it_once_too(folder, tmp_path, monkeypatch):
    monkeypatch.setattr(export, "PARALLEL_MIN", 1)
    summary = export.export_vg(Dataset(folder), str(tmp_path / "vg"), load_label_set())
    assert summary.images == 3 and summary.relations and summary.duplicates == 1
    assert not summary.skipped


def test_check_reports_it_and_one_call_removes_it(folder, capsys):
    assert main(["check", str(folder)]) == 1
    assert "f1.xml: duplicate: relation 2 (id 7): duplicate relation" in capsys.readouterr().out
    removed = remove_duplicate_relations(str(folder / "f1.xml"))
    assert len(removed) == 1 and "kept once" in removed[0]
    assert [r.key for r in read_voc(folder / "f1.xml").relations.values()] == [
        (1, "left of", 2)]
    assert [v.writer for v in versions(str(folder / "f1.xml"))] == ["window", "outside"]
    assert main(["check", str(folder)]) == 0
    assert remove_duplicate_relations(str(folder / "f0.xml")) == []  # nothing to do: untouched
    assert versions(str(folder / "f0.xml")) == []
