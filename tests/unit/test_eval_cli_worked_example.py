"""`labelimg-rel eval` on four frames worked out by hand (figures in the comments)."""

from __future__ import annotations

import json

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation

PREDICATES = ["left of", "right of", "above", "below"]


def frame(folder, name, boxes, rels):
    make_image(folder / name, (200, 100))
    ann = ImageAnnotation(filename=name, width=200, height=100)
    for label, rect in boxes:
        ann.add_box(label, rect)
    for s, p, o in rels:
        ann.add_relation(s, p, o)
    write_voc(ann, str(folder / (name[:-4] + ".xml")))


@pytest.fixture
def example(tmp_path):
    images = tmp_path / "images"
    (tmp_path / "predicates.txt").write_text("\n".join(PREDICATES) + "\n")
    cup, robot = ("cup", (0, 0, 9, 9)), ("robot manipulator", (20, 0, 29, 9))
    # f1: cup left of robot, robot right of cup (both involve the robot)
    frame(images, "f1.jpg", [cup, robot], [(1, "left of", 2), (2, "right of", 1)])
    # f2: cup above cup
    frame(images, "f2.jpg", [cup, ("cup", (0, 20, 9, 29))], [(1, "above", 2)])
    frame(images, "f3.jpg", [cup], [])  # no labelled relations: left out
    frame(images, "f4.jpg", [cup, robot], [(1, "below", 2)])  # no prediction: left out
    doc = {"format": "labelimg-rel-predictions", "version": 1, "predicates": PREDICATES,
           "images": [
               {"file": "f1.jpg",
                "boxes": [{"label": "cup", "box": [0, 0, 9, 9], "score": 1.0},
                          {"label": "robot manipulator", "box": [20, 0, 29, 9], "score": 1.0}],
                # best predicates: left of (right), left of (wrong; right of only second)
                "relations": [{"subject": 0, "object": 1, "scores": [0.6, 0.1, 0.2, 0.1]},
                              {"subject": 1, "object": 0, "scores": [0.5, 0.4, 0.05, 0.05]}]},
               {"file": "f2.jpg",
                # shifted 3 px: IoU (10 - 3) / (10 + 3) = 0.54 >= 0.5
                "boxes": [{"label": "cup", "box": [0, 3, 9, 12], "score": 0.9},
                          {"label": "cup", "box": [0, 20, 9, 29], "score": 0.9}],
                "relations": [[0, 1, "above", 0.9]]},
               {"file": "elsewhere.jpg", "boxes": [], "relations": []}]}
    (tmp_path / "preds.json").write_text(json.dumps(doc))
    return tmp_path


def run(capsys, example, *extra):
    code = main(["eval", str(example / "images"), "--predictions", str(example / "preds.json"),
                 "--predicates", str(example / "predicates.txt"), *extra])
    return code, capsys.readouterr().out


def test_eval_figures_equal_the_hand_computed_example(example, capsys):
    code, out = run(capsys, example, "--json")
    assert code == 1  # scored, but the predictions name an image that is not in the folder
    got = json.loads(out)
    assert got["images"] == {"labelled": 4, "evaluated": 2, "no_labelled_relations": 1,
                             "no_predicted_relations": 1, "not_in_predictions": 1}
    assert got["predictions"]["missing_images"] == ["elsewhere.jpg"]
    a = got["all"]
    assert a["recall_gc"]["@20"] == pytest.approx((1 / 2 + 1) / 2)  # f1 1 of 2, f2 1 of 1
    assert a["recall_nogc"]["@100"] == pytest.approx(1.0)  # 'right of' is f1's 2nd candidate
    # mR: left of 1, right of 0, above 1, below never scored (f4 left out) -> 0; / 4 predicates
    assert a["mean_recall_gc"]["@50"] == pytest.approx(0.5)
    assert a["mean_recall_present_gc"]["@50"] == pytest.approx(2 / 3)
    assert a["mean_recall_nogc"]["@50"] == pytest.approx(0.75)
    assert a["per_predicate"]["gc"]["right of"]["@100"] == 0.0
    assert a["per_predicate"]["gc"]["below"]["@100"] is None
    assert got["robot"]["recall_gc"]["@20"] == pytest.approx(0.5)  # f1 only
    assert got["other"]["recall_gc"]["@20"] == pytest.approx(1.0)  # f2 only
    assert (got["robot"]["images"], got["other"]["images"]) == (1, 1)


def test_eval_box_just_under_iou_half_does_not_match(example, capsys):
    doc = json.loads((example / "preds.json").read_text())
    doc["images"][1]["boxes"][0]["box"] = [0, 4, 9, 13]  # IoU 6 / 14 = 0.43
    (example / "preds.json").write_text(json.dumps(doc))
    _code, out = run(capsys, example, "--json")
    assert json.loads(out)["all"]["recall_gc"]["@20"] == pytest.approx((1 / 2 + 0) / 2)
    # predcls: a predicted box stands for the labelled box it overlaps by IoU >= 0.5 only
    _code, out = run(capsys, example, "--json", "--mode", "predcls")
    assert json.loads(out)["all"]["recall_gc"]["@20"] == pytest.approx((1 / 2 + 0) / 2)


def test_eval_per_image_lists_worst_first_and_says_what_was_left_out(example, capsys):
    code, out = run(capsys, example, "--per-image")
    assert code == 1
    assert "1 without labelled relations, 1 without predicted relations" in out
    listing = out[out.index("per image, worst first"):].splitlines()[1:]
    assert [line.split(":")[0].strip() for line in listing] == ["f1.jpg", "f2.jpg"]
    assert "involving the robot" in out and "left of" in out
