"""Commands write only what they were asked to, where they were asked: every refusal leaves the
inputs byte-identical and says why in one line."""

import hashlib
import json
import os

import pytest

from labelimg_rel.cli import main
from labelimg_rel.export import MANIFEST_NAME
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation


def tree_hash(folder) -> dict[str, str]:
    """Every file below ``folder`` with its content hash and mode."""
    out = {}
    for root, _dirs, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as fh:
                digest = hashlib.sha256(fh.read()).hexdigest()
            out[os.path.relpath(path, folder)] = f"{digest} {os.stat(path).st_mode:o}"
    return out


def one_line_error(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert err and err[-1].startswith("labelimg-rel: ") and "Traceback" not in "".join(err)
    return err[-1]


@pytest.fixture
def dataset(demo_data, tmp_path):
    """The demo laid out as a user has it: root/images, root/labels, root/poses.csv."""
    return tmp_path / "demo", demo_data


def export(demo_data, out, *extra):
    return main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(out), *extra])


@pytest.mark.parametrize("where", ["labels", "images", "root", "inside_images"])
def test_export_into_an_input_is_refused(dataset, capsys, where):
    root, demo = dataset
    before = tree_hash(root)
    out = {"labels": demo["labels"], "images": demo["images"], "root": root,
           "inside_images": os.path.join(demo["images"], "vg")}[where]
    assert export(demo, out) == 2
    assert "input" in one_line_error(capsys)
    assert tree_hash(root) == before


def test_export_into_a_foreign_folder_is_refused_then_merged_with_overwrite(dataset, tmp_path,
                                                                            capsys):
    _root, demo = dataset
    out = tmp_path / "results"
    out.mkdir()
    (out / "results.txt").write_text("my evaluation numbers\n")
    assert export(demo, out) == 2
    assert "not empty" in one_line_error(capsys)
    assert os.listdir(out) == ["results.txt"]
    assert export(demo, out, "--overwrite") == 0
    assert (out / "results.txt").read_text() == "my evaluation numbers\n"
    assert (out / "objects.json").exists() and (out / MANIFEST_NAME).exists()


def test_export_with_overwrite_still_deletes_nothing_in_an_input(dataset, capsys):
    root, demo = dataset
    before = tree_hash(root)
    assert export(demo, demo["labels"], "--overwrite") == 0
    after = tree_hash(root)
    assert {k: v for k, v in after.items() if k in before} == before  # nothing lost or changed
    added = set(after) - set(before)
    assert added == {os.path.join("labels", n) for n in
                     ("image_data.json", "objects.json", "relationships.json",
                      "scene_graphs.json", "synsets.json", MANIFEST_NAME)}


def test_previous_export_is_replaced_whole_but_not_with_foreign_files(dataset, tmp_path, capsys):
    _root, demo = dataset
    out = tmp_path / "vg"
    assert export(demo, out) == 0
    first = json.loads((out / "image_data.json").read_text())
    assert export(demo, out, "--include-unlabelled") == 0  # a previous export: replaced
    assert len(json.loads((out / "image_data.json").read_text())) > len(first)
    assert sorted(os.listdir(out)) == sorted(json.loads((out / MANIFEST_NAME).read_text())
                                             ["files"] + [MANIFEST_NAME])
    (out / "notes.txt").write_text("keep me")
    assert export(demo, out) == 2
    assert "previous export did not write" in one_line_error(capsys)
    assert (out / "notes.txt").read_text() == "keep me"


def test_export_onto_a_file_is_refused(dataset, tmp_path, capsys):
    _root, demo = dataset
    target = tmp_path / "taken"
    target.write_text("x")
    assert export(demo, target) == 2
    assert "not a folder" in one_line_error(capsys)
    assert target.read_text() == "x"


def _vg_folder(tmp_path, names):
    vg = tmp_path / "vg_in"
    vg.mkdir()
    ids = list(range(1, len(names) + 1))
    (vg / "image_data.json").write_text(json.dumps(
        [{"image_id": i, "width": 100, "height": 80, "file_name": n}
         for i, n in zip(ids, names, strict=True)]))
    (vg / "scene_graphs.json").write_text(json.dumps(
        [{"image_id": i, "objects": [{"object_id": 10 * i, "x": 1, "y": 2, "w": 30, "h": 20,
                                      "names": ["cup"]}], "relationships": []} for i in ids]))
    return vg


def test_import_names_never_escape_the_output_folder(tmp_path, capsys):
    vg = _vg_folder(tmp_path, ["../escape.jpg", str(tmp_path / "abs.jpg"), "..", "ok.jpg"])
    out = tmp_path / "out"
    assert main(["import", "vg", str(vg), "-o", str(out)]) == 1
    printed = capsys.readouterr().out
    assert sorted(n for n in os.listdir(out) if n != ".labelimg-rel") == [
        "abs.xml", "escape.xml", "ok.xml"]
    assert "'..'" in printed and "1 images skipped" in printed
    assert read_voc(out / "escape.xml").filename == "escape.jpg"
    assert not (tmp_path / "escape.xml").exists() and not (tmp_path / "abs.xml").exists()


def test_import_refuses_to_replace_annotations_unless_asked(tmp_path, capsys):
    vg = _vg_folder(tmp_path, ["a.jpg", "b.jpg"])
    out = tmp_path / "labels"
    out.mkdir()
    mine = ImageAnnotation(filename="a.jpg", width=100, height=80)
    mine.add_box("my label", (5, 5, 50, 50))
    write_voc(mine, out / "a.xml")
    before = tree_hash(out)
    assert main(["import", "vg", str(vg), "-o", str(out)]) == 2
    assert "--overwrite" in one_line_error(capsys)
    assert tree_hash(out) == before and not (out / "b.xml").exists()
    assert main(["import", "vg", str(vg), "-o", str(out), "--overwrite"]) == 0
    assert [b.label for b in read_voc(out / "a.xml").boxes.values()] == ["cup"]


def test_convert_refuses_to_replace_and_reports_name_collisions(demo_data, tmp_path, capsys):
    out = tmp_path / "voc"
    args = ["convert", demo_data["labels"], "--to", "voc", "-o", str(out), "--images",
            demo_data["images"]]
    assert main(args) == 0
    before = tree_hash(out)
    assert main(args) == 2
    assert "already exist" in one_line_error(capsys)
    assert tree_hash(out) == before
    assert main(args + ["--overwrite"]) == 0
    src = tmp_path / "mixed"
    src.mkdir()
    ann = ImageAnnotation(filename="a.jpg", width=100, height=80)
    write_voc(ann, src / "a.xml")
    (src / "a.json").write_text(json.dumps([{"image": "a.jpg", "annotations": [],
                                             "predicates": []}]))
    assert main(["convert", str(src), "--to", "createml-rel", "-o", str(tmp_path / "j")]) == 1
    assert "same name" in capsys.readouterr().err
    assert [n for n in os.listdir(tmp_path / "j") if n != ".labelimg-rel"] == ["a.json"]


def test_demo_refuses_a_non_empty_folder(tmp_path, capsys):
    out = tmp_path / "d"
    out.mkdir()
    (out / "labels").mkdir()
    (out / "labels" / "mine.xml").write_text("<annotation/>")
    assert main(["demo", str(out), "-n", "2", "--width", "128", "--height", "96"]) == 2
    assert "not empty" in one_line_error(capsys)
    assert os.listdir(out / "labels") == ["mine.xml"]
    assert main(["demo", str(tmp_path / "new"), "-n", "2", "--width", "128",
                 "--height", "96"]) == 0


def test_suggest_write_skips_a_read_only_file(demo_data, capsys):
    labels = demo_data["labels"]
    boxes_only = sorted(n for n in os.listdir(labels) if n.endswith(".xml")
                        and not read_voc(os.path.join(labels, n)).relations)[0]
    path = os.path.join(labels, boxes_only)
    os.chmod(path, 0o444)
    before = open(path, "rb").read()
    assert main(["suggest", demo_data["images"], "--save-dir", labels, "--write"]) == 1
    out = capsys.readouterr().out
    assert f"not written: {path}: is read-only (mode 0444)" in out
    assert open(path, "rb").read() == before and os.stat(path).st_mode & 0o777 == 0o444


@pytest.mark.parametrize("command", ["export", "check", "suggest"])
@pytest.mark.parametrize("problem", ["save_dir", "classes", "predicates", "inverses",
                                     "empty_images", "file_as_folder"])
def test_missing_paths_are_errors(demo_data, tmp_path, capsys, command, problem):
    if problem == "inverses" and command == "export":
        pytest.skip("export takes no inverses")
    images, labels = demo_data["images"], demo_data["labels"]
    extra: list[str] = []
    if problem == "save_dir":
        labels = str(tmp_path / "lables")  # a typo
    elif problem == "empty_images":
        images = str(tmp_path / "empty")
        os.mkdir(images)
    elif problem == "file_as_folder":
        images = os.path.join(demo_data["images"], sorted(os.listdir(images))[0])
    else:
        extra = [f"--{problem}", str(tmp_path / f"no_{problem}.txt")]
    args = {"export": ["export", "vg", images, "-o", str(tmp_path / "vg")],
            "check": ["check", images], "suggest": ["suggest", images, "--write"]}[command]
    before = tree_hash(demo_data["labels"])
    assert main(args + ["--save-dir", labels] + extra) == 2
    line = one_line_error(capsys)
    assert any(s in line for s in ("no such", "no images", "expected a folder")), line
    assert tree_hash(demo_data["labels"]) == before
    assert not (tmp_path / "vg").exists()


def test_only_verified_on_reference_files_says_what_it_did(demo_data, tmp_path, capsys):
    assert export(demo_data, tmp_path / "vg", "--only-verified") == 0
    out = capsys.readouterr().out
    assert "reference JSON files, which carry no verified flag" in out
    assert "exported 0 image(s)" in out
