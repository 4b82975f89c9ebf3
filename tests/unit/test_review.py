"""Consistency review: each issue kind found on a crafted file, none on clean ones."""

import json
import os

from labelimg_rel.cli import main
from labelimg_rel.cli.review import check_dataset
from labelimg_rel.dataset import Dataset
from labelimg_rel.paths import load_label_set
from tests.conftest import make_image

SIZE = "<size><width>400</width><height>300</height><depth>3</depth></size>"


def obj(oid, name, x1=10, y1=10, x2=50, y2=50):
    return (f"<object><id>{oid}</id><name>{name}</name><bndbox><xmin>{x1}</xmin><ymin>{y1}</ymin>"
            f"<xmax>{x2}</xmax><ymax>{y2}</ymax></bndbox></object>")


def rel(rid, s, p, o):
    return (f"<relation><id>{rid}</id><subject_id>{s}</subject_id><predicate>{p}</predicate>"
            f"<object_id>{o}</object_id></relation>")


CASES = {
    "contradiction": obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
    + rel(1, 1, "left of", 2) + rel(2, 1, "right of", 2),
    "inverse_conflict": obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
    + rel(1, 1, "left of", 2) + rel(2, 2, "left of", 1),
    "self_relation": obj(1, "red container") + rel(1, 1, "left of", 1),
    "duplicate": obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
    + rel(1, 1, "left of", 2) + rel(2, 1, "left of", 2),
    "missing_box": obj(1, "red container") + rel(1, 1, "left of", 9),
    "unknown_label": obj(1, "spoon"),
    "unknown_predicate": obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
    + rel(1, 1, "inside", 2),
    "box_outside": obj(1, "red container", 10, 10, 450, 50),
    "geometry": obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
    + rel(1, 1, "right of", 2),
    "unreadable": "<broken",
}
CLEAN = (obj(1, "red container") + obj(2, "orange container", 100, 10, 150, 50)
         + rel(1, 1, "left of", 2) + rel(2, 2, "right of", 1))


def write_case(folder, name, body):
    make_image(folder / f"{name}.png", (400, 300))
    text = body if body.startswith("<broken") else \
        f"<annotation><filename>{name}.png</filename>{SIZE}{body}</annotation>"
    (folder / f"{name}.xml").write_text(text)


def test_every_issue_kind_is_found_and_clean_files_have_none(tmp_path):
    for kind, body in CASES.items():
        write_case(tmp_path, kind, body)
    write_case(tmp_path, "zclean", CLEAN)
    results = {name: issues for name, _, issues in
               check_dataset(Dataset(tmp_path), load_label_set(), geometry=True)}
    for kind in CASES:
        kinds = {i.kind for i in results[f"{kind}.png"]}
        assert kind in kinds, (kind, results[f"{kind}.png"])
    assert results["zclean.png"] == []
    contradiction = next(i for i in results["contradiction.png"] if i.kind == "contradiction")
    assert contradiction.relation_ids == [1, 2]


def test_ambiguous_and_unresolved_reference_relations_are_issues(tmp_path):
    make_image(tmp_path / "a.png", (400, 300))
    boxes = [{"label": "red container", "coordinates": {"x": x, "y": 50, "width": 20,
                                                          "height": 20}} for x in (50, 200)]
    preds = [{"ID": "1", "subject_label": "red container", "object_label": "red container",
              "predicate": "left of"},  # the layout says which red: resolved, still listed
             {"ID": "2", "subject_label": "red container", "object_label": "red container",
              "predicate": "above"},  # fits neither pair: ambiguous
             {"ID": "3", "subject_label": "red container", "object_label": "spoon",
              "predicate": "left of"}]
    (tmp_path / "a.json").write_text(json.dumps([{"image": "a.png", "annotations": boxes,
                                                  "predicates": preds}]))
    [(_, _, issues)] = check_dataset(Dataset(tmp_path), load_label_set())
    assert sorted(i.kind for i in issues) == ["ambiguous", "resolved", "unresolved"]


def test_check_cli_json_and_exit_codes(tmp_path, capsys):
    write_case(tmp_path, "a", CASES["contradiction"])
    assert main(["check", str(tmp_path), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["issues"] == 1 and report["files"][0]["issues"][0]["relation_ids"] == [1, 2]
    (tmp_path / "a.xml").write_text(
        f"<annotation><filename>a.png</filename>{SIZE}{CLEAN}</annotation>")
    assert main(["check", str(tmp_path)]) == 0
    assert "0 issue(s)" in capsys.readouterr().out


def test_suggest_cli_fills_missing_pairs_only(demo_data, capsys):
    images, labels = demo_data["images"], demo_data["labels"]
    assert main(["suggest", images, "--save-dir", labels]) == 0
    assert "would add 12 relation(s) to 1 file(s)" in capsys.readouterr().out
    before = {n: open(f"{labels}/{n}").read() for n in os.listdir(labels) if n.endswith(".xml")}
    assert main(["suggest", images, "--save-dir", labels, "--write"]) == 0
    assert "added 12 relation(s) to 1 file(s)" in capsys.readouterr().out
    ds = Dataset(images, labels)
    filled, _ = ds.load(ds.images[2])
    assert len(filled.relations) == 12
    changed = [n for n, text in before.items() if open(f"{labels}/{n}").read() != text]
    assert changed == [ds.images[2].replace(".jpg", ".xml")]
