"""A custom predicate set is honoured by suggestions (``suggest``, G, the effector suggester),
``check`` and the inverse file: geometric predicates are mapped by name, and only those the set
holds are proposed."""

from __future__ import annotations

import json

import pytest

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.effector import suggest_with_effector
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.review import label_set_notes
from labelimg_rel.spatial import spatial_names, suggest_missing, suggestion_note
from tests.conftest import make_image


def three_boxes() -> ImageAnnotation:
    """#1 and #2 side by side, #3 below #1."""
    ann = ImageAnnotation(filename="a.png", width=400, height=300)
    ann.add_box("red container", (10, 10, 50, 50))
    ann.add_box("orange container", (200, 10, 240, 50))
    ann.add_box("yellow container", (10, 250, 50, 290))
    return ann


@pytest.fixture
def folder(tmp_path):
    images = tmp_path / "images"
    make_image(images / "a.png", (400, 300))
    write_voc(three_boxes(), images / "a.xml")
    return images


def predicates_file(tmp_path, *names, name="preds.txt"):
    path = tmp_path / name
    path.write_text("\n".join(names) + "\n")
    return str(path)


def test_names_are_mapped_and_the_sets_spelling_is_written(tmp_path, folder, capsys):
    preds = predicates_file(tmp_path, "Left_of", "Right_of", "holds")
    assert main(["suggest", str(folder), "--predicates", preds, "--write"]) == 0
    out = capsys.readouterr().out
    assert "note: the predicate set has no above/below" in out
    assert "added 2 relation(s)" in out  # only the horizontal pair; #3 is below #1, #2
    ann, _ = Dataset(folder).load("a.png")
    assert sorted(r.key for r in ann.relations.values()) == [(1, "Left_of", 2),
                                                              (2, "Right_of", 1)]
    assert main(["check", str(folder), "--predicates", preds]) == 0
    out = capsys.readouterr().out
    assert "unknown_predicate" not in out and "0 issue(s)" in out
    assert "no inverse given for 'Left_of', 'Right_of'" in out


def test_a_set_without_geometric_predicates_gets_no_suggestions_and_says_so(tmp_path, folder,
                                                                           capsys):
    preds = predicates_file(tmp_path, "holds", "near")
    assert main(["suggest", str(folder), "--predicates", preds, "--write"]) == 0
    out = capsys.readouterr().out
    assert ("note: the predicate set has none of left of/right of/above/below: no suggestions"
            in out)
    assert "added 0 relation(s)" in out


def test_check_geometry_uses_the_same_mapping(tmp_path, folder, capsys):
    ann = three_boxes()
    ann.add_relation(1, "Right_of", 2)  # wrong: #1 is left of #2
    ann.add_relation(3, "Below", 1)
    write_voc(ann, folder / "a.xml")
    preds = predicates_file(tmp_path, "Left_of", "Right_of", "Above", "Below")
    inverses = tmp_path / "inv.txt"
    inverses.write_text("Left_of | Right_of\nAbove | Below\n")
    assert main(["check", str(folder), "--predicates", preds, "--inverses", str(inverses),
                 "--geometry", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    [issue] = report["files"][0]["issues"]
    assert issue["kind"] == "geometry" and "boxes look 'Left_of'" in issue["message"]
    assert report["notes"] == []


def test_g_and_the_effector_suggester_take_the_label_set():
    ann = three_boxes()
    labels = load_label_set()
    labels.predefined_predicates = ["to the left of", "to the right of", "above"]
    g = suggest_missing(ann, labels)
    assert (1, "to the left of", 2) in g and (3, "below", 1) not in g
    assert (1, "above", 3) in g
    assert suggest_with_effector(ann, labels=labels) == g
    assert suggest_missing(ann) == suggest_with_effector(ann)  # default set: unchanged
    assert suggestion_note(labels) == ("the predicate set has no below: pairs laid out that "
                                       "way get no suggestion")
    assert suggestion_note(load_label_set()) is None


def test_the_first_spelling_in_the_file_wins_and_meaning_needs_the_sets_own_name():
    names = spatial_names(["left", "Left of", "right of"])
    assert names.spelling == {"left of": "left", "right of": "right of"}
    assert names.meaning("left") == "left of" and names.meaning("Left of") is None
    assert spatial_names([]).spelling == spatial_names(None).spelling


def test_inverse_pairs_naming_other_predicates_are_noted(tmp_path):
    preds = predicates_file(tmp_path, "left of", "right of")
    inverses = tmp_path / "inv.txt"
    inverses.write_text("left of | right of\ninside | contains\n")
    labels = load_label_set(None, preds, str(inverses))
    notes = label_set_notes(labels)
    assert any("'contains', 'inside'" in n for n in notes)
    assert not any("no inverse given" in n for n in notes)


@pytest.mark.parametrize("command", ["check", "suggest", "stats"])
@pytest.mark.parametrize("option", ["--classes", "--predicates", "--inverses"])
def test_every_command_reads_the_label_files_the_same_way(folder, tmp_path, capsys, command,
                                                          option):
    assert main([command, str(folder), option, str(tmp_path / "missing.txt")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "missing.txt" in err[0]
