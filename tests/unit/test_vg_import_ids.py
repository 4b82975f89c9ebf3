"""``import vg``: image_data.json may key images by ``id`` (VG 1.0/1.4; the VG driver accepts
both), and an image that cannot be used is skipped with the reason that applies."""

from __future__ import annotations

import json

from labelimg_rel.cli import main
from labelimg_rel.formats.vg import read_vg
from labelimg_rel.formats.voc import read_voc


def graph(image_id, key="image_id"):
    return {key: image_id, "objects": [
        {"object_id": 10 * image_id + 1, "x": 5, "y": 5, "w": 20, "h": 20, "names": ["cup"]},
        {"object_id": 10 * image_id + 2, "x": 50, "y": 5, "w": 20, "h": 20, "names": ["bowl"]}],
        "relationships": [{"relationship_id": image_id, "predicate": "left of",
                           "subject_id": 10 * image_id + 1, "object_id": 10 * image_id + 2}]}


def write_vg(folder, info, graphs=None):
    folder.mkdir(parents=True, exist_ok=True)
    if info is not None:
        (folder / "image_data.json").write_text(json.dumps(info))
    (folder / "scene_graphs.json").write_text(json.dumps(graphs or [graph(1), graph(2)]))
    return folder


def test_image_data_keyed_by_id_imports_every_image(tmp_path, capsys):
    vg = write_vg(tmp_path / "vg", [{"id": 1, "width": 640, "height": 480, "url": "x/1.jpg"},
                                    {"id": 2, "width": 640.0, "height": 480, "url": "x/2.jpg"}])
    anns, report = read_vg(str(vg))
    assert [a.filename for a in anns] == ["1.jpg", "2.jpg"] and report.skipped_images == []
    assert [len(a.relations) for a in anns] == [1, 1]
    assert main(["import", "vg", str(vg), "-o", str(tmp_path / "out")]) == 0
    assert "imported 2 image(s)" in capsys.readouterr().out
    assert (read_voc(tmp_path / "out" / "2.xml").width, 480) == (640, 480)


def test_ids_given_as_text_in_one_file_match_numbers_in_another(tmp_path):
    vg = write_vg(tmp_path / "vg", [{"image_id": "1", "width": 64, "height": 48}],
                  [graph(1)])
    anns, report = read_vg(str(vg))
    assert len(anns) == 1 and report.skipped_images == []


def test_objects_layout_keyed_by_id_too(tmp_path):
    vg = tmp_path / "vg"
    vg.mkdir()
    (vg / "image_data.json").write_text(json.dumps([{"id": 3, "width": 64, "height": 48}]))
    g = graph(3)
    (vg / "objects.json").write_text(json.dumps([{"id": 3, "objects": g["objects"]}]))
    (vg / "relationships.json").write_text(json.dumps([{"id": 3,
                                                         "relationships": g["relationships"]}]))
    anns, report = read_vg(str(vg))
    assert len(anns) == 1 and len(anns[0].relations) == 1 and not report.problems


def test_each_unusable_image_says_why(tmp_path):
    vg = write_vg(tmp_path / "vg", [{"id": 1, "width": "wide", "height": 480},
                                    {"width": 5, "height": 5}],
                  [graph(1), graph(2)])
    _anns, report = read_vg(str(vg))
    first, second = report.skipped_images
    assert "width/height in image_data.json must be whole numbers" in first and "'wide'" in first
    assert "image 2: not listed in image_data.json" in second
    assert "1 of its 2 entries have no usable image_id or id" in second
    assert not any("no usable width/height" in line for line in report.skipped_images)


def test_a_missing_image_data_file_is_named(tmp_path, capsys):
    vg = write_vg(tmp_path / "vg", None, [graph(1)])
    assert main(["import", "vg", str(vg), "-o", str(tmp_path / "out")]) == 1
    assert "no image_data.json in the folder" in capsys.readouterr().out
