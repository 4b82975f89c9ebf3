"""The ranking's disagreement counts, kept as scores once and counted at any thresholds, equal
the number of rows ``prediction_review.disagreements`` lists one frame at a time, on
randomised frames (label mix-ups, boxes just under and over IoU 0.5, duplicate and self
predictions, full and partial score vectors, unknown predicates) at thresholds that hit
scores exactly; and a frame read from its file scores as its annotation does."""

from __future__ import annotations

import random

import numpy as np
import pytest

from labelimg_rel.model import ImageAnnotation
from labelimg_rel.prediction_review import disagreements
from labelimg_rel.predictions import FramePrediction
from labelimg_rel.predictions_rank_scores import (
    RankScores,
    annotation_scores,
    record_scores,
)
from labelimg_rel.sgg_eval_core import EvalRecord

LABELS = ["cup", "bowl", "robot manipulator"]
ORDER = ["left of", "right of", "on"]


def random_frame(rng: random.Random, name: str, partial: bool
                 ) -> tuple[ImageAnnotation, FramePrediction]:
    ann = ImageAnnotation(filename=name, width=800, height=600)
    for _ in range(rng.randint(1, 5)):
        x, y = rng.randint(0, 600), rng.randint(0, 400)
        ann.add_box(rng.choice(LABELS), (x, y, x + 30, y + rng.choice([20, 40])))
    if rng.random() < 0.3:  # two labelled boxes alike: a predicted one takes the first
        first = next(iter(ann.boxes.values()))
        ann.add_box(first.label, first.rect)
    ids = list(ann.boxes)
    for _ in range(rng.randint(0, 6) if len(ids) > 1 else 0):
        s, o = rng.sample(ids, 2)
        p = rng.choice([*ORDER, "beside"])  # "beside": no column in the score vectors
        if ann.find_relation(s, p, o) is None:
            ann.add_relation(s, p, o)
    boxes, labels, scores = [], [], []
    for b in list(ann.boxes.values()) + [None] * rng.randint(0, 2):
        if b is None:  # a box no label overlaps
            x, y = rng.randint(0, 700), rng.randint(0, 500)
            boxes.append((x, y, x + 30, y + 30))
        else:  # shifted 10 px: IoU over 0.5; 11 px: under
            dx = rng.choice([0, 0, 10, 11])
            boxes.append((b.xmin + dx, b.ymin, b.xmax + dx, b.ymax))
        labels.append(b.label if b is not None and rng.random() < 0.8 else rng.choice(LABELS))
        scores.append(rng.choice([0.5, 0.25, rng.random()]))
    pairs, predicates, rel_scores, vectors = [], [], [], []
    for _ in range(rng.randint(0, 25)):
        s, o = rng.randrange(len(boxes)), rng.randrange(len(boxes))  # s == o now and then
        vec = [rng.choice([0.2, 0.5, round(rng.random(), 2)]) for _ in ORDER]
        if partial and rng.random() < 0.3:
            vec[rng.randrange(len(vec))] = np.nan  # not given
        p = rng.choice([*ORDER, "beside"])
        pairs.append((s, o))
        predicates.append(p)
        rel_scores.append(vec[ORDER.index(p)] if p in ORDER and not np.isnan(
            vec[ORDER.index(p)]) else rng.random())
        vectors.append(vec)
    frame = FramePrediction(name, np.array(boxes, dtype=float).reshape(-1, 4), labels,
                            np.array(scores), np.array(pairs, dtype=np.int64).reshape(-1, 2),
                            predicates, np.array(rel_scores),
                            np.array(vectors).reshape(-1, len(ORDER)) if rng.random() < 0.7
                            else None)
    return ann, frame


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("dense_max", [0, 1 << 16])  # triples sorted, or in a table
def test_counts_at_any_thresholds_equal_the_one_by_one_rows(seed, dense_max, monkeypatch):
    import labelimg_rel.predictions_rank_scores as scores

    monkeypatch.setattr(scores, "DENSE_MAX", dense_max)
    rng = random.Random(seed)
    frames = [random_frame(rng, f"{i}.jpg", partial=seed % 2 == 1) for i in range(60)]
    table = RankScores.of([(ann.filename, annotation_scores(ann, f, ORDER))
                           for ann, f in frames])
    seen = sorted({float(v) for _a, f in frames for v in [*f.scores, *f.rel_scores]})
    thresholds = [0.0, 0.2, 0.5, 1.0, *rng.sample(seen, 6), *(rng.random() for _ in range(4))]
    for _ in range(12):
        tb, tr = rng.choice(thresholds), rng.choice(thresholds)
        want = [(ann.filename, len(disagreements(ann, f, tb, tr, ORDER))) for ann, f in frames]
        assert table.counts(tb, tr) == want, (tb, tr)
    assert any(n for _name, n in table.counts(0.0, 0.0))


def test_a_frame_read_from_its_file_scores_as_its_annotation():
    rng = random.Random(99)
    for i in range(40):
        ann, frame = random_frame(rng, f"{i}.jpg", partial=False)
        ids = list(ann.boxes)
        row = {b: k for k, b in enumerate(ids)}
        rels = list(ann.relations.values())
        rec = EvalRecord(800, 600, [ann.boxes[b].label for b in ids],
                         [(ann.boxes[b].xmin, ann.boxes[b].ymin,
                           ann.boxes[b].xmax - ann.boxes[b].xmin,
                           ann.boxes[b].ymax - ann.boxes[b].ymin) for b in ids],
                         [r.predicate for r in rels],
                         [(row[r.subject_id], row[r.object_id]) for r in rels])
        a, b = annotation_scores(ann, frame, ORDER), record_scores(rec, frame, ORDER)
        for field in ("missing", "low", "boxes"):
            assert np.array_equal(getattr(a, field), getattr(b, field)), field
