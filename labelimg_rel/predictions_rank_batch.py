"""``predictions_rank_scores.frame_scores`` for every ranked frame at once (Qt-free).

One frame at a time is some forty small numpy calls (about 2.5 s of the ranking worker's CPU
on 10,000 frames). Here all frames' boxes and relations are laid end to end, each tagged with
its frame, and the same rules run once over the whole: the (predicted, labelled) box pairs of
a frame, the best same-label match (the first of equal overlaps), the distinct unlabelled
triples' best scores, each labelled relation's best predicted score on its pair and the
predicted boxes no labelled box overlaps. The counts at any thresholds are those of the
one-by-one code (``tests/unit/test_ranking_batch_counts_unchanged.py``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .prediction_review import MATCH_IOU
from .predictions import FramePrediction
from .predictions_rank_scores import RankScores, Triples, frame_scores
from .sgg_eval_core import EvalRecord

BUDGET = 2_000_000  # box pairs and relations laid end to end at once


@dataclass
class RankedFrame:
    """One labelled frame as ``frame_scores`` takes it (boxes index ``labels``/``rects``)."""

    name: str
    labels: list[str]
    rects: np.ndarray  # (n, 4) xyxy
    rels: Triples
    frame: FramePrediction


def record_frame(name: str, rec: EvalRecord, frame: FramePrediction) -> RankedFrame:
    """A frame read from its file (x, y, w, h boxes), as ``record_scores`` takes it."""
    rects = np.array(rec.boxes, dtype=np.float64).reshape(-1, 4)
    rects[:, 2:] += rects[:, :2]  # x, y, w, h -> xyxy
    rels = [(s, p, o) for (s, o), p in zip(rec.pairs, rec.predicates, strict=True)]
    return RankedFrame(name, list(rec.labels), rects, rels, frame)


def _ids(values: list[str], table: dict[str, int]) -> np.ndarray:
    """Each name's number in ``table`` (new names numbered as they come)."""
    for v in dict.fromkeys(values):
        if v not in table:
            table[v] = len(table)
    return np.fromiter(map(table.__getitem__, values), dtype=np.int64, count=len(values))


def _pair_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """IoU of row i of ``a`` with row i of ``b``: ``sgg_eval.box_iou``'s arithmetic, so equal
    overlaps and the 0.5 cut come out as there."""
    area_a = (a[:, 2] - a[:, 0] + 1) * (a[:, 3] - a[:, 1] + 1)
    area_b = (b[:, 2] - b[:, 0] + 1) * (b[:, 3] - b[:, 1] + 1)
    lt = np.maximum(a[:, :2], b[:, :2])
    rb = np.minimum(a[:, 2:], b[:, 2:])
    wh = np.clip(rb - lt + 1, 0, None)
    inter = wh[:, 0] * wh[:, 1]
    return inter / (area_a + area_b - inter)


def _cross(count_a: np.ndarray, count_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every (a, b) pair of the same frame, as global row indices into the end-to-end arrays
    (frame f has ``count_a[f]`` rows of a and ``count_b[f]`` of b)."""
    start_a = np.concatenate([[0], np.cumsum(count_a)[:-1]])
    start_b = np.concatenate([[0], np.cumsum(count_b)[:-1]])
    per = count_a * count_b
    frame = np.repeat(np.arange(len(per)), per)
    k = np.arange(int(per.sum())) - np.repeat(np.cumsum(per) - per, per)
    nb = np.maximum(count_b[frame], 1)
    return start_a[frame] + k // nb, start_b[frame] + k % nb


def scores_batch(frames: list[RankedFrame], order: list[str]) -> RankScores:
    """Every frame's scores, concatenated as ``RankScores.of`` would hold them; in runs of
    frames whose box pairs and relations stay within BUDGET (memory stays small)."""
    parts, start, used = [], 0, 0
    for i, f in enumerate(frames):
        size = len(f.frame.boxes) * len(f.labels) + len(f.frame.predicates) + len(f.rels)
        if i > start and used + size > BUDGET:
            parts.append(_scores(frames[start:i], order))
            start, used = i, 0
        used += size
    if start < len(frames) or not parts:
        parts.append(_scores(frames[start:], order))
    if len(parts) == 1:
        return parts[0]
    offsets = np.cumsum([0, *(len(p.names) for p in parts[:-1])])

    def joined(at: str, values: str) -> tuple[np.ndarray, np.ndarray]:
        return (np.concatenate([getattr(p, at) + k for p, k in zip(parts, offsets, strict=True)]),
                np.concatenate([getattr(p, values) for p in parts]))

    return RankScores([n for p in parts for n in p.names], *joined("missing_at", "missing"),
                      *joined("low_at", "low"), *joined("boxes_at", "boxes"))


def _scores(frames: list[RankedFrame], order: list[str]) -> RankScores:
    widths = {f.frame.rel_all.shape[1] for f in frames if f.frame.rel_all is not None}
    if widths - {len(order)}:  # score vectors not in ``order``'s columns: as frame_scores does
        return RankScores.of([(f.name, frame_scores(f.labels, f.rects, f.rels, f.frame, order))
                              for f in frames])
    n_f = len(frames)
    names: dict[str, int] = {}
    preds: dict[str, int] = {}
    n_pred = np.array([len(f.frame.boxes) for f in frames], dtype=np.int64)
    n_lab = np.array([len(f.labels) for f in frames], dtype=np.int64)
    n_rel = np.array([len(f.frame.predicates) for f in frames], dtype=np.int64)
    n_gt = np.array([len(f.rels) for f in frames], dtype=np.int64)
    lab_start = np.concatenate([[0], np.cumsum(n_lab)[:-1]]).astype(np.int64)
    pred_start = np.concatenate([[0], np.cumsum(n_pred)[:-1]]).astype(np.int64)
    pbox = np.concatenate([np.asarray(f.frame.boxes, np.float64).reshape(-1, 4)
                           for f in frames] or [np.zeros((0, 4))])
    lbox = np.concatenate([np.asarray(f.rects, np.float64).reshape(-1, 4)
                           for f in frames] or [np.zeros((0, 4))])
    plab = _ids([x for f in frames for x in f.frame.labels], names)
    llab = _ids([x for f in frames for x in f.labels], names)
    pscore = np.concatenate([np.asarray(f.frame.scores, np.float64).reshape(-1)
                             for f in frames] or [np.zeros(0)])
    # boxes: each predicted box's best same-label labelled box, and whether any overlaps
    pi, li = _cross(n_pred, n_lab)
    iou = _pair_iou(pbox[pi], lbox[li])
    most = np.full(len(pbox), -np.inf)
    np.maximum.at(most, pi, iou)
    free = most < MATCH_IOU  # no labelled box (of any label) overlaps it enough
    same = plab[pi] == llab[li]
    best = np.full(len(pbox), -1.0)
    np.maximum.at(best, pi[same], iou[same])
    take = same & (iou == best[pi]) & (iou >= MATCH_IOU)
    first = np.full(len(pbox), len(lbox), dtype=np.int64)
    np.minimum.at(first, pi[take], li[take])  # the first of equal overlaps
    matched = np.where(first < len(lbox), first, -1)  # a global labelled row, or -1
    # predicted relations between two different matched boxes
    rel_frame = np.repeat(np.arange(n_f), n_rel)
    pairs = np.concatenate([np.asarray(f.frame.pairs, np.int64).reshape(-1, 2)
                            for f in frames] or [np.zeros((0, 2), np.int64)])
    s = matched[pairs[:, 0] + pred_start[rel_frame]] if len(pairs) else np.zeros(0, np.int64)
    o = matched[pairs[:, 1] + pred_start[rel_frame]] if len(pairs) else np.zeros(0, np.int64)
    ok = np.flatnonzero((s >= 0) & (o >= 0) & (s != o))
    s, o, at = s[ok], o[ok], rel_frame[ok]
    every = [p for f in frames for p in f.frame.predicates]
    rel_pred = _ids([every[i] for i in ok.tolist()], preds)  # only where both ends matched
    rel_scores = np.concatenate([np.asarray(f.frame.rel_scores, np.float64).reshape(-1)
                                 for f in frames] or [np.zeros(0)])[ok]
    gt_frame = np.repeat(np.arange(n_f), n_gt)
    gs = np.array([r[0] for f in frames for r in f.rels], dtype=np.int64) + lab_start[gt_frame]
    go = np.array([r[2] for f in frames for r in f.rels], dtype=np.int64) + lab_start[gt_frame]
    gp = _ids([r[1] for f in frames for r in f.rels], preds)
    n_l, n_p = max(len(lbox), 1), max(len(preds), 1)
    # missing: the best score of each distinct predicted triple that is not labelled
    code = (s * n_p + rel_pred) * n_l + o
    distinct, first_of, where = np.unique(code, return_index=True, return_inverse=True)
    top = np.zeros(len(distinct))
    np.maximum.at(top, where.reshape(-1), rel_scores)
    keep = ~np.isin(distinct, (gs * n_p + gp) * n_l + go)
    missing, missing_frame = top[keep], at[first_of[keep]]
    # low: each labelled relation's best predicted score on its pair
    pair = s * n_l + o
    by_pair = np.argsort(pair, kind="stable")
    want = gs * n_l + go
    lo_i = np.searchsorted(pair[by_pair], want, side="left")
    hi_i = np.searchsorted(pair[by_pair], want, side="right")
    span = hi_i - lo_i
    g_of = np.repeat(np.arange(len(want)), span)
    r_of = by_pair[np.arange(int(span.sum())) - np.repeat(np.cumsum(span) - span, span)
                   + np.repeat(lo_i, span)]
    own = np.where(rel_pred[r_of] == gp[g_of], rel_scores[r_of], np.nan)
    col = {p: i for i, p in reversed(list(enumerate(order)))}
    cols = np.array([col.get(r[1], -1) for f in frames for r in f.rels], dtype=np.int64)
    has_all = np.array([f.frame.rel_all is not None for f in frames], dtype=bool)
    if len(order) and has_all.any():  # read from each frame's vectors: no (R, P) copy of all
        use = np.flatnonzero((cols[g_of] >= 0) & has_all[gt_frame[g_of]])
        row = ok[r_of[use]]  # the predicted relation's row, end to end
        frame_of = rel_frame[row]
        local = row - np.concatenate([[0], np.cumsum(n_rel)[:-1]])[frame_of]
        col_of = cols[g_of[use]]
        vec = np.empty(len(use))
        bounds = np.flatnonzero(np.diff(frame_of)) + 1  # frame_of ascends with g
        for lo, hi in zip([0, *bounds.tolist()], [*bounds.tolist(), len(use)], strict=True):
            if hi > lo:
                rel_all = frames[int(frame_of[lo])].frame.rel_all
                assert rel_all is not None
                vec[lo:hi] = np.asarray(rel_all, np.float64)[local[lo:hi], col_of[lo:hi]]
        own[use] = vec
    low = np.full(len(want), -np.inf)
    real = ~np.isnan(own)
    np.maximum.at(low, g_of[real], own[real])
    box_frame = np.repeat(np.arange(n_f), n_pred)
    return RankScores([f.name for f in frames], missing_frame, missing,
                      gt_frame, low, box_frame[free], pscore[free])
