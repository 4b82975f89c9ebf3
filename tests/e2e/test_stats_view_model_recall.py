"""The Statistics view shows the loaded model's recall per predicate as bars (all relations
and those involving the robot), the same figures `eval` prints."""

from __future__ import annotations

import json

from labelimg_rel.dataset import Dataset
from labelimg_rel.sgg_eval import evaluate


def test_statistics_view_shows_model_recall_bars(make_window, demo_data, qtbot, tmp_path):
    ds = Dataset(demo_data["images"], demo_data["labels"])
    images = []
    for name in ds.images:
        ann, _p = ds.load(name, remember=False)
        if ann is None:
            continue
        ids = list(ann.boxes)
        images.append({"file": name,
                       "boxes": [{"label": ann.boxes[b].label, "box": list(ann.boxes[b].rect),
                                  "score": 1.0} for b in ids],
                       # the model never says 'right of'
                       "relations": [[ids.index(r.subject_id), ids.index(r.object_id),
                                      r.predicate, 0.9] for r in ann.relations.values()
                                     if r.predicate != "right of"]})
    path = tmp_path / "preds.json"
    path.write_text(json.dumps({"format": "labelimg-rel-predictions", "version": 1,
                                "images": images}))
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.predictions.load(str(path))
    window.predictions.rank_button.click()
    ev = window.predictions.ranking.evaluation
    frames = [(n, ds.load(n, remember=False)[0]) for n in ds.images]
    want = evaluate([(n, a) for n, a in frames if a is not None], window.predictions.preds,
                    list(window.labels.predicates))
    assert ev.to_json() == want.to_json()
    window.acts.stats.trigger()
    dlg = window.stats_dialog
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not None, timeout=20000)
    bars = {c.section.key: dict(c.section.bars) for c in dlg.charts}
    assert bars["recall_all"]["right of"] == 0
    assert bars["recall_all"]["left of"] == 100
    assert set(bars["recall_robot"]) <= set(bars["recall_all"])
    chart = next(c for c in dlg.charts if c.section.key == "recall_all")
    assert chart.isVisible() and chart.height() > 0 and "R@50" in chart.section.note
