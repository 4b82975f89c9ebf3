"""The ranking's scores made for all frames at once count the same disagreements, at any
thresholds, as the frame-by-frame scores did, on the randomised frames of
``test_ranking_counts_follow_thresholds`` (label mix-ups, IoU just under and over 0.5,
duplicates, self-relations, partial and missing score vectors, unknown predicates), and so
rank the frames the same."""

from __future__ import annotations

import random

import numpy as np
import pytest
from test_ranking_counts_follow_thresholds import ORDER, random_frame

from labelimg_rel.predictions_rank import FrameRanking
from labelimg_rel.predictions_rank_batch import RankedFrame, scores_batch
from labelimg_rel.predictions_rank_scores import RankScores, annotation_scores


def ranked(ann, frame) -> RankedFrame:
    ids = list(ann.boxes)
    row = {b: i for i, b in enumerate(ids)}
    rects = np.array([ann.boxes[b].rect for b in ids], dtype=np.float64).reshape(-1, 4)
    rels = [(row[r.subject_id], r.predicate, row[r.object_id]) for r in ann.relations.values()]
    return RankedFrame(ann.filename, [ann.boxes[b].label for b in ids], rects, rels, frame)


def order_of(counts) -> list[str]:
    model = FrameRanking()
    model.set_counts(counts)
    return model.order


@pytest.mark.parametrize("seed", range(8))
def test_batched_scores_rank_frames_as_one_by_one(seed):
    rng = random.Random(1000 + seed)
    frames = [random_frame(rng, f"{i}.jpg", partial=seed % 2 == 1) for i in range(80)]
    if seed % 4 == 3:
        for _ann, f in frames:
            f.rel_all = None  # no score vectors at all
    one = RankScores.of([(ann.filename, annotation_scores(ann, f, ORDER)) for ann, f in frames])
    batch = scores_batch([ranked(ann, f) for ann, f in frames], ORDER)
    seen = sorted({float(v) for _a, f in frames for v in [*f.scores, *f.rel_scores]})
    thresholds = [0.0, 0.2, 0.5, 1.0, *rng.sample(seen, 8), *(rng.random() for _ in range(4))]
    for tb in thresholds:
        for tr in thresholds:
            assert batch.counts(tb, tr) == one.counts(tb, tr), (tb, tr)
    assert order_of(batch.counts(0.3, 0.3)) == order_of(one.counts(0.3, 0.3))
    assert any(n for _name, n in batch.counts(0.0, 0.0))


def test_batched_scores_of_no_frames_and_bare_frames():
    assert scores_batch([], ORDER).counts(0.5, 0.5) == []
    rng = random.Random(7)
    ann, frame = random_frame(rng, "a.jpg", partial=False)
    bare = RankedFrame("b.jpg", [], np.zeros((0, 4)), [], frame)  # nothing labelled
    one = RankScores.of([("a.jpg", annotation_scores(ann, frame, ORDER)),
                         ("b.jpg", annotation_scores(type(ann)("b.jpg", 800, 600), frame,
                                                     ORDER))])
    batch = scores_batch([ranked(ann, frame), bare], ORDER)
    assert batch.counts(0.0, 0.0) == one.counts(0.0, 0.0)
    assert batch.counts(0.5, 0.5) == one.counts(0.5, 0.5)


def test_batched_scores_in_small_runs_count_the_same(monkeypatch):
    import labelimg_rel.predictions_rank_batch as batch_module

    rng = random.Random(3)
    frames = [random_frame(rng, f"{i}.jpg", partial=True) for i in range(50)]
    whole = scores_batch([ranked(ann, f) for ann, f in frames], ORDER)
    monkeypatch.setattr(batch_module, "BUDGET", 40)  # a run of a frame or a few
    runs = scores_batch([ranked(ann, f) for ann, f in frames], ORDER)
    for tb, tr in ((0.0, 0.0), (0.25, 0.5), (0.5, 0.2), (1.0, 1.0)):
        assert runs.counts(tb, tr) == whole.counts(tb, tr)
