"""How many disagreements each frame has at any thresholds, from one comparison (Qt-free).

``prediction_review.disagreements`` lists one labelled frame's rows at given thresholds. The
ranking needs only how many there are, for every frame, and anew whenever a threshold slider
settles. So each frame is compared with its predictions once, keeping the one score each
possible row is judged by; the counts at any thresholds are then a comparison and a bincount
over all frames at once (milliseconds for 10,000 frames, so the window re-ranks in place):

* ``missing``: the best score of each predicted triple between two labelled boxes that is not
  labelled (a row when it reaches the relation threshold);
* ``low``: each labelled relation's best predicted score, -inf when the model has none (a row
  when it is under the relation threshold);
* ``boxes``: the score of each predicted box no labelled box overlaps (a row when it reaches
  the box threshold).

The rules are ``disagreements``' (the same matching, the same comparisons);
``tests/unit/test_ranking_counts_follow_thresholds.py`` checks the counts against its rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import ImageAnnotation
from .prediction_review import MATCH_IOU
from .predictions import FramePrediction
from .sgg_eval import box_iou
from .sgg_eval_core import EvalRecord

DENSE_MAX = 1 << 16  # possible triples of a frame counted in a table rather than sorted
Triples = list[tuple[int, str, int]]  # labelled relations: subject index, predicate, object index


@dataclass
class FrameScores:
    missing: np.ndarray
    low: np.ndarray
    boxes: np.ndarray


def frame_scores(labels: list[str], rects: np.ndarray, rels: Triples, frame: FramePrediction,
                 order: list[str]) -> FrameScores:
    """One frame's scores (see the module); boxes are indices into ``labels``/``rects``."""
    n_pred, n_lab = len(frame.boxes), len(labels)
    matched = np.full(n_pred, -1, dtype=np.int64)
    free = np.ones(n_pred, dtype=bool)
    if n_lab and n_pred:
        overlap = box_iou(frame.boxes, rects)  # (predicted, labelled)
        names = {name: i for i, name in enumerate(dict.fromkeys(labels))}
        same = np.array([names.get(name, -1) for name in frame.labels])[:, None] == \
            np.array([names[name] for name in labels])[None, :]
        row = np.where(same, overlap, -1.0)
        best = row.argmax(1)  # the first of equal overlaps, as disagreements takes it
        matched = np.where(row[np.arange(n_pred), best] >= MATCH_IOU, best, -1)
        free = overlap.max(1) < MATCH_IOU
    pid = {p: i for i, p in enumerate(dict.fromkeys([*frame.predicates,
                                                     *(p for _s, p, _o in rels)]))}
    n_p = max(len(pid), 1)
    pairs = np.asarray(frame.pairs, dtype=np.int64).reshape(-1, 2)
    s, o = matched[pairs[:, 0]], matched[pairs[:, 1]]
    ok = np.flatnonzero((s >= 0) & (o >= 0) & (s != o))
    s, o = s[ok], o[ok]
    rel_pred = np.array([pid[p] for p in frame.predicates], dtype=np.int64)[ok] if len(ok) \
        else np.zeros(0, dtype=np.int64)
    rel_scores = np.asarray(frame.rel_scores, dtype=np.float64)[ok]
    ls = np.array([r[0] for r in rels], dtype=np.int64)
    lp = np.array([pid[r[1]] for r in rels], dtype=np.int64)
    lo = np.array([r[2] for r in rels], dtype=np.int64)
    missing = _unlabelled_best((s * n_p + rel_pred) * max(n_lab, 1) + o, rel_scores,
                               (ls * n_p + lp) * max(n_lab, 1) + lo, n_lab * n_lab * n_p)
    # each labelled relation against the predictions on its pair: its predicate's score
    on_pair = (s[None, :] == ls[:, None]) & (o[None, :] == lo[:, None])  # (G, R')
    own = np.where(rel_pred[None, :] == lp[:, None], rel_scores[None, :], np.nan)
    if frame.rel_all is not None:
        col = {p: i for i, p in reversed(list(enumerate(order)))}  # order.index
        cols = np.array([col.get(r[1], -1) for r in rels], dtype=np.int64)
        full = np.asarray(frame.rel_all, dtype=np.float64)[ok]
        vec = full[:, np.maximum(cols, 0)].T if full.shape[1] else np.full(own.shape, np.nan)
        own = np.where((cols >= 0)[:, None], vec, own)
    got = np.where(on_pair & ~np.isnan(own), own, -np.inf)
    low = got.max(1, initial=-np.inf) if len(rels) else np.zeros(0)
    return FrameScores(missing, low, np.asarray(frame.scores, dtype=np.float64)[free])


def _unlabelled_best(codes: np.ndarray, scores: np.ndarray, labelled: np.ndarray, space: int
                     ) -> np.ndarray:
    """The best score of each distinct triple ``codes`` holds that is not ``labelled``, from 0
    as ``disagreements`` counts (any order: only how many pass a threshold matters). Codes
    index a table when there are few possible triples, else they are sorted."""
    if space <= DENSE_MAX:
        best = np.zeros(space)
        np.maximum.at(best, codes, scores)
        keep = np.zeros(space, dtype=bool)
        keep[codes] = True
        keep[labelled] = False
        return best[keep]
    distinct, where = np.unique(codes, return_inverse=True)
    best = np.zeros(len(distinct))
    np.maximum.at(best, where.reshape(-1), scores)
    return best[~np.isin(distinct, labelled)]


def annotation_scores(ann: ImageAnnotation, frame: FramePrediction, order: list[str]
                      ) -> FrameScores:
    ids = list(ann.boxes)
    row = {bid: i for i, bid in enumerate(ids)}
    rects = np.array([ann.boxes[b].rect for b in ids], dtype=np.float64).reshape(-1, 4)
    rels = [(row[r.subject_id], r.predicate, row[r.object_id]) for r in ann.relations.values()]
    return frame_scores([ann.boxes[b].label for b in ids], rects, rels, frame, order)


def record_scores(rec: EvalRecord, frame: FramePrediction, order: list[str]) -> FrameScores:
    rects = np.array(rec.boxes, dtype=np.float64).reshape(-1, 4)
    rects[:, 2:] += rects[:, :2]  # x, y, w, h -> xyxy
    rels = [(s, p, o) for (s, o), p in zip(rec.pairs, rec.predicates, strict=True)]
    return frame_scores(rec.labels, rects, rels, frame, order)


@dataclass
class RankScores:
    """Every ranked frame's scores, concatenated: ``counts`` at any thresholds at once."""

    names: list[str]
    missing_at: np.ndarray  # frame index of each score
    missing: np.ndarray
    low_at: np.ndarray
    low: np.ndarray
    boxes_at: np.ndarray
    boxes: np.ndarray

    @classmethod
    def of(cls, frames: list[tuple[str, FrameScores]]) -> RankScores:
        def joined(field: str) -> tuple[np.ndarray, np.ndarray]:
            parts = [getattr(f, field) for _n, f in frames]
            at = np.repeat(np.arange(len(parts)), [len(p) for p in parts])
            return at, np.concatenate(parts) if parts else np.zeros(0)

        return cls([n for n, _f in frames], *joined("missing"), *joined("low"),
                   *joined("boxes"))

    def counts(self, box_threshold: float, rel_threshold: float) -> list[tuple[str, int]]:
        """(frame, disagreements at these thresholds), in the frames' order."""
        n = len(self.names)
        total = np.bincount(self.missing_at[self.missing >= rel_threshold], minlength=n) + \
            np.bincount(self.low_at[self.low < rel_threshold], minlength=n) + \
            np.bincount(self.boxes_at[self.boxes >= box_threshold], minlength=n)
        return list(zip(self.names, total.tolist(), strict=True))
