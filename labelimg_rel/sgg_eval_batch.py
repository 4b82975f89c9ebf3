"""``sgg_eval.image_ranks`` for many images at once, for SGB's complete score vectors.

Scoring 10,000 frames one by one is 10,000 rounds of some fifty small numpy calls; here the
frames of a chunk are padded to common sizes and ranked by the same rules in one pass (padded
boxes, triples and candidates can never match, and they sort after every real one, so the
stable orders are those of the one-by-one code). Only for predictions whose every relation
carries a full, finite score vector (SGB's output); others are ranked one by one.
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from .sgg_eval_core import KS, NEVER, NOGC_TOP, GroundTruth, Predicted

BUDGET = 3_000_000  # padded elements of the largest array of a chunk


def _iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(B, N, M) IoU of (B, N, 4) and (B, M, 4) xyxy boxes, SGB's +1 pixel convention."""
    area_a = (a[..., 2] - a[..., 0] + 1) * (a[..., 3] - a[..., 1] + 1)
    area_b = (b[..., 2] - b[..., 0] + 1) * (b[..., 3] - b[..., 1] + 1)
    lt = np.maximum(a[:, :, None, :2], b[:, None, :, :2])
    rb = np.minimum(a[:, :, None, 2:], b[:, None, :, 2:])
    wh = np.clip(rb - lt + 1, 0, None)
    inter = wh[..., 0] * wh[..., 1]
    return inter / (area_a[:, :, None] + area_b[:, None, :] - inter)


def _first(match: np.ndarray) -> np.ndarray:
    """(B, G): the first rank at which each labelled triple is matched, or NEVER."""
    if not match.shape[2]:
        return np.full(match.shape[:2], NEVER, dtype=np.int64)
    return np.where(match.any(2), match.argmax(2), NEVER)


def chunks(sizes: list[tuple[int, int, int, int, int]]) -> Iterator[slice]:
    """Consecutive slices of images whose padded arrays stay within BUDGET; ``sizes`` are
    (gt boxes, gt relations, predicted boxes, predicted relations, predicates) per image."""
    start, top = 0, [0, 0, 0, 0, 0]
    for i, size in enumerate(sizes):
        grown = [max(x, y) for x, y in zip(top, size, strict=True)]
        ng, g, m, r, p = grown
        if i > start and (i - start + 1) * max(g * r, r * p, ng * m, 1) > BUDGET:
            yield slice(start, i)
            start, grown = i, list(size)
        top = grown
    if start < len(sizes):
        yield slice(start, len(sizes))


def ranks_batch(gts: list[GroundTruth], preds: list[Predicted], mode: str = "sgdet",
                iou: float = 0.5) -> list[dict[str, np.ndarray]]:
    """``image_ranks`` of each (gt, pred) pair; every pred has a complete ``rel_all``."""
    n_b = len(gts)
    if not n_b:
        return []
    ng = max(len(g.boxes) for g in gts)
    n_g = max(len(g.rels) for g in gts)
    n_m = max(len(p.boxes) for p in preds)
    n_r = max(len(p.pairs) for p in preds)
    n_p = preds[0].rel_all.shape[1] if preds[0].rel_all is not None else 0
    gb, gl = np.zeros((n_b, ng, 4)), np.full((n_b, ng), -1, dtype=np.int64)
    gv = np.zeros((n_b, ng), dtype=bool)
    rels, relv = np.zeros((n_b, n_g, 3), dtype=np.int64), np.zeros((n_b, n_g), dtype=bool)
    pb, pl = np.zeros((n_b, n_m, 4)), np.full((n_b, n_m), -2, dtype=np.int64)
    pv, pscore = np.zeros((n_b, n_m), dtype=bool), np.zeros((n_b, n_m))
    pairs, rv = np.zeros((n_b, n_r, 2), dtype=np.int64), np.zeros((n_b, n_r), dtype=bool)
    ra = np.zeros((n_b, n_r, n_p))
    for i, (g, p) in enumerate(zip(gts, preds, strict=True)):
        n, k, m, r = len(g.boxes), len(g.rels), len(p.boxes), len(p.pairs)
        gb[i, :n], gl[i, :n], gv[i, :n] = g.boxes, g.labels, True
        rels[i, :k], relv[i, :k] = g.rels, True
        pb[i, :m], pl[i, :m], pv[i, :m], pscore[i, :m] = p.boxes, p.labels, True, p.scores
        pairs[i, :r], rv[i, :r] = p.pairs, True
        if r:
            ra[i, :r] = p.rel_all
    bi = np.arange(n_b)[:, None]
    if mode != "sgdet" and ng and n_m:  # predicted boxes stand for the labelled ones
        overlap = np.where(gv[:, None, :], _iou(pb, gb), -1.0)  # (B, M, Ng)
        best, good = overlap.argmax(2), (overlap.max(2) >= iou) & pv
        pb = np.where(good[..., None], gb[bi, best], pb)
        if mode == "predcls":
            pl = np.where(good, gl[bi, best], pl)
    ok_box = (_iou(gb, pb) >= iou) & (gl[:, :, None] == pl[:, None, :]) \
        & gv[:, :, None] & pv[:, None, :]  # (B, Ng, M)
    gs, go, gp = rels[..., 0], rels[..., 1], rels[..., 2]
    ps, po = pairs[..., 0], pairs[..., 1]
    b3 = bi[:, :, None]
    pair_ok = ok_box[b3, gs[:, :, None], ps[:, None, :]] & \
        ok_box[b3, go[:, :, None], po[:, None, :]]  # (B, G, R)
    best_pred = ra.argmax(2) if n_p else np.zeros((n_b, n_r), dtype=np.int64)
    best_score = np.take_along_axis(ra, best_pred[..., None], 2)[..., 0] if n_p \
        else np.zeros((n_b, n_r))
    triple = np.where(rv, best_score * pscore[bi, ps] * pscore[bi, po], -np.inf)
    order = np.argsort(-triple, axis=1, kind="stable")[:, :max(KS)]
    gc = pair_ok[b3, np.arange(n_g)[None, :, None], order[:, None, :]] \
        & (gp[:, :, None] == best_pred[bi, order][:, None, :]) & rv[bi, order][:, None, :]
    obj = pv.astype(np.float64) if mode == "predcls" else pscore
    per_pair = obj[bi, ps] * obj[bi, po]
    cand = np.where(rv[..., None], per_pair[..., None] * ra, -np.inf).reshape(n_b, -1)
    top = np.argsort(-cand, axis=1, kind="stable")[:, :NOGC_TOP]
    rows, kinds = np.divmod(top, max(n_p, 1))
    nogc = pair_ok[b3, np.arange(n_g)[None, :, None], rows[:, None, :]] \
        & (gp[:, :, None] == kinds[:, None, :]) & rv[bi, rows][:, None, :]
    first_gc, first_nogc = _first(gc), _first(nogc)
    return [{"gc": first_gc[i, :len(g.rels)], "nogc": first_nogc[i, :len(g.rels)]}
            for i, g in enumerate(gts)]
