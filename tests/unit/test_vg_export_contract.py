"""The VG export, file by file: exact keys, types, global id uniqueness, one image order."""

import json
import os

import pytest

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.export import ExportCancelled, export_vg
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.paths import load_label_set

OBJECT_KEYS = {"object_id", "x", "y", "w", "h", "names", "synsets"}
END_KEYS = {"object_id", "x", "y", "w", "h", "name", "synsets"}


@pytest.fixture
def exported(demo_data, tmp_path, capsys):
    out = tmp_path / "vg"
    code = main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(out), "--poses", demo_data["poses"]])
    printed = capsys.readouterr().out
    files = {n: json.loads((out / n).read_text()) for n in os.listdir(out)}
    return code, printed, files


def test_files_and_exact_keys(exported):
    code, printed, files = exported
    assert code == 0
    vg_files = {"image_data.json", "objects.json", "relationships.json", "scene_graphs.json",
                "synsets.json"}
    assert set(files) == vg_files | {"labelimg-rel-export.json"}
    assert set(files["labelimg-rel-export.json"]["files"]) == vg_files  # the manifest
    assert files["synsets.json"] == []
    for img in files["image_data.json"]:
        assert set(img) == {"image_id", "url", "width", "height", "coco_id", "flickr_id",
                            "file_name", "robot_position", "robot_pixel"}
        assert img["coco_id"] is None and img["flickr_id"] is None
        assert (img["width"], img["height"]) == (480, 270)
        assert set(img["robot_position"]) == {"x", "y", "z", "stamp_ns"}
        assert isinstance(img["robot_position"]["stamp_ns"], int)
    for entry in files["objects.json"]:
        assert set(entry) == {"image_id", "objects"}
        for obj in entry["objects"]:
            assert set(obj) == OBJECT_KEYS
            assert all(isinstance(obj[k], int) for k in "xywh") and len(obj["names"]) == 1
    for entry in files["relationships.json"]:
        for rel in entry["relationships"]:
            assert set(rel) == {"relationship_id", "predicate", "synsets", "subject", "object"}
            assert set(rel["subject"]) == END_KEYS and set(rel["object"]) == END_KEYS
    for entry in files["scene_graphs.json"]:
        assert set(entry) == {"image_id", "objects", "relationships"}
        for rel in entry["relationships"]:
            assert set(rel) == {"relationship_id", "predicate", "synsets", "subject_id",
                                "object_id"}
    assert '"left of": 1' in printed  # the mapping is printed


def test_ids_unique_across_export_and_image_order_identical(exported):
    _, _, files = exported
    orders = [[e["image_id"] for e in files[n]] for n in
              ("image_data.json", "objects.json", "relationships.json", "scene_graphs.json")]
    assert all(o == orders[0] for o in orders) and len(orders[0]) == 5
    obj_ids = [o["object_id"] for e in files["objects.json"] for o in e["objects"]]
    rel_ids = [r["relationship_id"] for e in files["relationships.json"]
               for r in e["relationships"]]
    assert len(obj_ids) == len(set(obj_ids)) == 20
    assert len(rel_ids) == len(set(rel_ids)) == 48
    for graph, rels in zip(files["scene_graphs.json"], files["relationships.json"], strict=True):
        ids = {o["object_id"] for o in graph["objects"]}
        assert all(r["subject_id"] in ids and r["object_id"] in ids
                   for r in graph["relationships"])
        assert [r["subject"]["object_id"] for r in rels["relationships"]] == \
            [r["subject_id"] for r in graph["relationships"]]


def test_voc_to_vg_to_import_gives_the_same_boxes_and_relations(demo_data, tmp_path, capsys):
    out, back = tmp_path / "vg", tmp_path / "back"
    main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o", str(out)])
    assert main(["import", "vg", str(out), "-o", str(back)]) == 0
    ds = Dataset(demo_data["images"], demo_data["labels"])
    for name in sorted(n for n in os.listdir(back) if not n.startswith(".")):  # not the history
        original, _ = ds.load(name.replace(".xml", ".jpg"))
        again = read_voc(back / name)
        assert again.boxes == original.boxes
        assert [r.key for r in again.relations.values()] == \
            [r.key for r in original.relations.values()]


def test_only_verified_include_unlabelled_and_unknown_labels(demo_data, tmp_path, capsys):
    ds = Dataset(demo_data["images"], demo_data["labels"])
    ann, _ = ds.load(ds.images[1])
    ann.verified = True
    ann.add_box("spoon", (1, 1, 20, 20))
    ann.add_relation(5, "inside", 1)
    write_voc(ann, ds.save_path(ds.images[1]))
    out = tmp_path / "v"
    main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o",
          str(out), "--only-verified"])
    printed = capsys.readouterr().out
    data = json.loads((out / "image_data.json").read_text())
    assert [d["file_name"] for d in data] == [ds.images[1]]
    assert '"spoon": 5' in printed and '"inside": 5' in printed
    main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o",
          str(out), "--include-unlabelled"])
    assert len(json.loads((out / "image_data.json").read_text())) == 6


def test_problems_are_listed_and_set_exit_code_1(demo_data, tmp_path, capsys):
    ds = Dataset(demo_data["images"], demo_data["labels"])
    bad = ds.save_path(ds.images[1])
    with open(bad, "w") as fh:
        fh.write("<annotation><filename>x</filename></annotation>")  # no <size>
    code = main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(tmp_path / "v")])
    printed = capsys.readouterr().out
    assert code == 1
    assert "skipped: " in printed and "missing <size>" in printed
    assert "skipped with problems: 1" in printed


def test_empty_folder_and_bad_arguments_exit_2(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert main(["export", "vg", str(tmp_path / "empty"), "-o", str(tmp_path / "o")]) == 2
    assert "no images" in capsys.readouterr().err
    assert main(["export", "vg", str(tmp_path), "-o", "x", "--test-fraction", "2"]) == 2


def test_cancelled_or_failed_export_leaves_no_partial_folder(demo_data, tmp_path):
    ds = Dataset(demo_data["images"], demo_data["labels"])
    out = tmp_path / "vg"
    with pytest.raises(ExportCancelled):
        export_vg(ds, str(out), load_label_set(), progress=lambda done, total: done < total)
    assert os.listdir(tmp_path) == ["demo"]
    export_vg(ds, str(out), load_label_set())
    before = (out / "objects.json").read_bytes()
    with pytest.raises(ExportCancelled):
        export_vg(ds, str(out), load_label_set(), progress=lambda done, total: done < total)
    assert (out / "objects.json").read_bytes() == before  # the previous export stays whole
    assert sorted(os.listdir(tmp_path)) == ["demo", "vg"]


def test_parallel_reading_gives_the_same_export(demo_data, tmp_path, monkeypatch):
    from labelimg_rel import export

    ds = Dataset(demo_data["images"], demo_data["labels"])
    export_vg(ds, str(tmp_path / "seq"), load_label_set())
    monkeypatch.setattr(export, "PARALLEL_MIN", 1)
    monkeypatch.setattr(export, "PARALLEL_CHUNK", 2)
    export_vg(ds, str(tmp_path / "par"), load_label_set())
    for name in os.listdir(tmp_path / "seq"):
        assert (tmp_path / "par" / name).read_bytes() == (tmp_path / "seq" / name).read_bytes()


def test_urls_are_image_paths_relative_to_the_export(demo_data, tmp_path):
    ds = Dataset(demo_data["images"], demo_data["labels"])
    out = tmp_path / "vg"
    export_vg(ds, str(out), load_label_set())
    for entry in json.loads((out / "image_data.json").read_text()):
        assert (out / entry["url"]).resolve() == \
            (tmp_path / "demo" / "images" / entry["file_name"]).resolve()
