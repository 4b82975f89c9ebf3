"""`eval --poses --camera` says how far the predicted robot boxes are from the projected end
effector: the demo's true robot boxes hold it, boxes moved away do not."""

from __future__ import annotations

import json

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset


def write_predictions(demo, path, shift=0):
    ds = Dataset(demo["images"], demo["labels"])
    images = []
    for name in ds.images:
        ann, _p = ds.load(name, remember=False)
        if ann is None:
            continue
        ids = list(ann.boxes)
        boxes = []
        for b in ids:
            x1, y1, x2, y2 = ann.boxes[b].rect
            dx = shift if ann.boxes[b].label == "robot manipulator" else 0
            boxes.append({"label": ann.boxes[b].label, "box": [x1 + dx, y1, x2 + dx, y2],
                          "score": 0.9})
        images.append({"file": name, "boxes": boxes,
                       "relations": [[ids.index(r.subject_id), ids.index(r.object_id),
                                      r.predicate, 0.8] for r in ann.relations.values()]})
    path.write_text(json.dumps({"format": "labelimg-rel-predictions", "version": 1,
                                "images": images}))
    return str(path)


def run(demo, preds, capsys):
    code = main(["eval", demo["images"], "--save-dir", demo["labels"], "--predictions", preds,
                 "--poses", demo["poses"], "--camera", demo["camera"], "--json"])
    assert code == 0
    return json.loads(capsys.readouterr().out)


def test_eval_reports_robot_boxes_against_the_projected_end_effector(demo_data, tmp_path,
                                                                     capsys):
    got = run(demo_data, write_predictions(demo_data, tmp_path / "p.json"), capsys)
    eff = got["effector"]
    assert eff["frames"] >= 3 and eff["inside"] == eff["frames"]
    assert eff["to_box_px"]["max"] == 0.0
    assert got["robot"]["recall_gc"]["@20"] == 1.0 and got["robot"]["images"] >= 3
    moved = run(demo_data, write_predictions(demo_data, tmp_path / "q.json", shift=2000),
                capsys)["effector"]
    assert moved["inside"] == 0 and moved["to_box_px"]["median"] > 100


def test_eval_command_reading_equals_scoring_the_annotations(demo_data, tmp_path, capsys):
    """The command reads labels the export's fast way; the figures equal scoring the full
    annotations (as the window does)."""
    from labelimg_rel.paths import load_label_set
    from labelimg_rel.predictions import load_predictions
    from labelimg_rel.sgg_eval import evaluate

    preds_path = write_predictions(demo_data, tmp_path / "p.json", shift=7)
    got = run(demo_data, preds_path, capsys)
    ds = Dataset(demo_data["images"], demo_data["labels"])
    labels = load_label_set()
    frames = [(n, a) for n in ds.images if (a := ds.load(n, remember=False)[0]) is not None]
    for _n, a in frames:
        labels.absorb(a)
    want = evaluate(frames, load_predictions(preds_path, ds.images, labels), labels.predicates)
    for subset in ("all", "robot", "other"):
        assert got[subset] == json.loads(json.dumps(want.to_json()[subset]))
