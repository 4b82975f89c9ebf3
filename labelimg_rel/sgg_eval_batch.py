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


def _first_match(ok_box: np.ndarray, rels: np.ndarray, ps: np.ndarray, po: np.ndarray,
                 predicate: np.ndarray, valid: np.ndarray) -> np.ndarray:
    """(B, G): the rank of the first of the K ranked predictions (``ps``, ``po``,
    ``predicate``, ``valid``: (B, K)) that matches each labelled triple, or NEVER."""
    found = _first_match_by_code(ok_box, rels, ps, po, predicate, valid)
    return found if found is not None else _first_match_by_predicate(ok_box, rels, ps, po,
                                                                      predicate, valid)


def _first_match_by_code(ok_box: np.ndarray, rels: np.ndarray, ps: np.ndarray, po: np.ndarray,
                         predicate: np.ndarray, valid: np.ndarray) -> np.ndarray | None:
    """``_first_match`` when every predicted box stands for one labelled box at most (the
    usual case): each ranked prediction is then one (frame, subject, object, predicate) code,
    and each labelled triple finds its first rank by one sorted search. None otherwise."""
    n_b, n_g = rels.shape[:2]
    n_k = predicate.shape[1]
    if not n_g or not n_k:
        return np.full((n_b, n_g), NEVER, dtype=np.int64)
    n_gt = ok_box.shape[1]
    hits = ok_box.sum(1)  # (B, M): how many labelled boxes each predicted box finds
    if (hits > 1).any():
        return None
    stands = np.where(hits > 0, ok_box.argmax(1), -1)  # (B, M): the labelled box, or -1
    bi = np.arange(n_b)[:, None]
    ms, mo = stands[bi, ps], stands[bi, po]
    n_p = int(max(predicate.max(), rels[..., 2].max(), 0)) + 1
    code = ((bi * n_gt + ms) * n_gt + mo) * n_p + predicate
    code = np.where(valid & (ms >= 0) & (mo >= 0), code, -1).ravel()
    order = np.argsort(code, kind="stable")  # equal codes keep their ranks' order
    ranked = code[order]
    want = (((bi * n_gt + rels[..., 0]) * n_gt + rels[..., 1]) * n_p + rels[..., 2]).ravel()
    at = np.minimum(np.searchsorted(ranked, want), len(ranked) - 1)
    rank = order[at] % n_k  # the first of equal codes: the best rank
    return np.where(ranked[at] == want, rank, NEVER).reshape(n_b, n_g)


def _first_match_by_predicate(ok_box: np.ndarray, rels: np.ndarray, ps: np.ndarray,
                              po: np.ndarray, predicate: np.ndarray, valid: np.ndarray
                              ) -> np.ndarray:
    """``_first_match`` for any boxes: they are looked up only where the predicate agrees (a
    few in P), no (B, G, K) gathers."""
    n_b, n_g = rels.shape[:2]
    out = np.full((n_b, n_g), NEVER, dtype=np.int64)
    if not n_g or not predicate.shape[1]:
        return out
    b, g, k = np.nonzero((rels[:, :, 2, None] == predicate[:, None, :]) & valid[:, None, :])
    _b, n_gt_boxes, n_m = ok_box.shape
    flat, base = ok_box.reshape(-1), b * n_gt_boxes
    hit = flat[(base + rels[b, g, 0]) * n_m + ps[b, k]] & \
        flat[(base + rels[b, g, 1]) * n_m + po[b, k]]
    b, g, k = b[hit], g[hit], k[hit]
    if len(b):  # nonzero runs k upwards within each (b, g): the first is the best rank
        bg = b * n_g + g
        first = np.concatenate([[True], bg[1:] != bg[:-1]])
        np.put(out, bg[first], k[first])
    return out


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


def _pad(parts: list[np.ndarray], fill: float, tail: tuple[int, ...] = ()
         ) -> tuple[np.ndarray, np.ndarray]:
    """The images' arrays padded to the longest, (B, L, *tail), and (B, L) True where real;
    one concatenation and one scatter, not a numpy call per image."""
    counts = np.array([len(a) for a in parts], dtype=np.int64)
    width = int(counts.max()) if len(counts) else 0
    try:  # the readers give every part its (n, *tail) shape: one call, no reshape per part
        flat = np.concatenate(parts) if parts else np.zeros((0, *tail))
    except ValueError:
        flat = np.zeros((0, *tail))
    if flat.shape[1:] != tail or len(flat) != counts.sum():
        flat = np.concatenate([np.asarray(a).reshape(-1, *tail) for a in parts])
    out = np.full((len(parts), width, *tail), fill, dtype=flat.dtype if flat.size else
                  np.asarray(fill).dtype)
    real = np.arange(width)[None, :] < counts[:, None]
    out[real] = flat
    return out, real


def _top_stable(keys: np.ndarray, k: int) -> np.ndarray:
    """``np.argsort(keys, axis=1, kind="stable")[:, :k]`` without sorting whole rows: each
    row's k smallest keys are found by partition and only they are sorted, by key then
    column (the stable order). A row whose k-th key ties with keys beyond the cut (which of
    them a partition keeps is arbitrary) is sorted whole instead."""
    n = keys.shape[1]
    if n <= k:
        return np.argsort(keys, axis=1, kind="stable")
    top = np.sort(np.argpartition(keys, k - 1, axis=1)[:, :k], axis=1)  # columns ascending
    picked = np.take_along_axis(keys, top, 1)
    top = np.take_along_axis(top, np.argsort(picked, axis=1, kind="stable"), 1)
    kth = picked.max(1)
    tied = np.flatnonzero((keys <= kth[:, None]).sum(1) > k)
    if len(tied):
        top[tied] = np.argsort(keys[tied], axis=1, kind="stable")[:, :k]
    return top


def ranks_batch(gts: list[GroundTruth], preds: list[Predicted], mode: str = "sgdet",
                iou: float = 0.5) -> list[dict[str, np.ndarray]]:
    """``image_ranks`` of each (gt, pred) pair; every pred has a complete ``rel_all``."""
    n_b = len(gts)
    if not n_b:
        return []
    n_p = preds[0].rel_all.shape[1] if preds[0].rel_all is not None else 0
    gb, gv = _pad([g.boxes for g in gts], 0.0, (4,))
    gl, _ = _pad([g.labels for g in gts], -1)
    rels, _ = _pad([g.rels for g in gts], 0, (3,))
    pb, pv = _pad([p.boxes for p in preds], 0.0, (4,))
    pl, _ = _pad([p.labels for p in preds], -2)
    pscore, _ = _pad([p.scores for p in preds], 0.0)
    pairs, rv = _pad([p.pairs for p in preds], 0, (2,))
    ra, _ = _pad([p.rel_all for p in preds if p.rel_all is not None], 0.0, (n_p,))
    ng, n_m, n_r = gb.shape[1], pb.shape[1], pairs.shape[1]
    bi = np.arange(n_b)[:, None]
    if mode != "sgdet" and ng and n_m:  # predicted boxes stand for the labelled ones
        overlap = np.where(gv[:, None, :], _iou(pb, gb), -1.0)  # (B, M, Ng)
        best, good = overlap.argmax(2), (overlap.max(2) >= iou) & pv
        pb = np.where(good[..., None], gb[bi, best], pb)
        if mode == "predcls":
            pl = np.where(good, gl[bi, best], pl)
    ok_box = (_iou(gb, pb) >= iou) & (gl[:, :, None] == pl[:, None, :]) \
        & gv[:, :, None] & pv[:, None, :]  # (B, Ng, M)
    ps, po = pairs[..., 0], pairs[..., 1]
    best_pred = ra.argmax(2) if n_p else np.zeros((n_b, n_r), dtype=np.int64)
    best_score = np.take_along_axis(ra, best_pred[..., None], 2)[..., 0] if n_p \
        else np.zeros((n_b, n_r))
    triple = np.where(rv, best_score * pscore[bi, ps] * pscore[bi, po], -np.inf)
    order = np.argsort(-triple, axis=1, kind="stable")[:, :max(KS)]
    first_gc = _first_match(ok_box, rels, ps[bi, order], po[bi, order], best_pred[bi, order],
                            rv[bi, order])
    obj = pv.astype(np.float64) if mode == "predcls" else pscore
    per_pair = obj[bi, ps] * obj[bi, po]
    cand = np.where(rv[..., None], per_pair[..., None] * ra, -np.inf).reshape(n_b, -1)
    top = _top_stable(-cand, NOGC_TOP)
    rows, kinds = np.divmod(top, max(n_p, 1))
    first_nogc = _first_match(ok_box, rels, ps[bi, rows], po[bi, rows], kinds, rv[bi, rows])
    return [{"gc": first_gc[i, :len(g.rels)], "nogc": first_nogc[i, :len(g.rels)]}
            for i, g in enumerate(gts)]
