"""`eval`'s figures equal a plain, loop-by-loop reading of SGB's definitions on randomised
cases (score ties, duplicate predictions, boxes just under and over IoU 0.5, images without
relations), in sgdet, sgcls and predcls, and a small example worked out by hand."""

from __future__ import annotations

import abc
import ast
import functools
import os
import random
import subprocess

import numpy as np
import pytest

from labelimg_rel.formats.predictions_files import RawFile, RawImage
from labelimg_rel.model import Box, ImageAnnotation, LabelSet, Relation
from labelimg_rel.predictions import prediction_set
from labelimg_rel.sgg_eval import KS, evaluate

CLASSES = ["cup", "bowl", "robot manipulator"]
PREDICATES = ["left of", "right of", "above", "below", "on"]


# ---- the definitions, written out --------------------------------------------------------
def ref_iou(a, b):
    iw = min(a[2], b[2]) - max(a[0], b[0]) + 1
    ih = min(a[3], b[3]) - max(a[1], b[1]) + 1
    if iw <= 0 or ih <= 0:
        return 0.0
    inter = iw * ih
    area = lambda r: (r[2] - r[0] + 1) * (r[3] - r[1] + 1)  # noqa: E731
    return inter / (area(a) + area(b) - inter)


def ref_image(gt, pred, mode, thr):
    """gt: (boxes, labels, [(s, o, p)]); pred: (boxes, labels, scores, [(s, o, {p: score})]).
    Returns {"gc"/"nogc": {K: set of matched gt indices}}."""
    g_boxes, g_labels, g_rels = gt
    p_boxes, p_labels, p_scores, p_rels = pred
    p_boxes, p_labels = list(p_boxes), list(p_labels)
    if mode != "sgdet":  # the model saw the labelled boxes: each predicted box is its best one
        for i, b in enumerate(p_boxes):
            ious = [ref_iou(b, g) for g in g_boxes]
            j = max(range(len(ious)), key=lambda j: (ious[j], -j))
            if ious[j] >= thr:
                p_boxes[i] = g_boxes[j]
                if mode == "predcls":
                    p_labels[i] = g_labels[j]

    def matches(s, o, p):
        return {g for g, (gs, go, gp) in enumerate(g_rels)
                if gp == p and g_labels[gs] == p_labels[s] and g_labels[go] == p_labels[o]
                and ref_iou(g_boxes[gs], p_boxes[s]) >= thr
                and ref_iou(g_boxes[go], p_boxes[o]) >= thr}

    gc = []
    for r, (s, o, vec) in enumerate(p_rels):
        best = max(vec, key=lambda p: (vec[p], -p))  # first of equal maxima
        gc.append((-(vec[best] * p_scores[s] * p_scores[o]), r, s, o, best))
    gc.sort()
    obj = [1.0] * len(p_scores) if mode == "predcls" else p_scores
    nogc = sorted((-(obj[s] * obj[o] * v), r, p, s, o)
                  for r, (s, o, vec) in enumerate(p_rels) for p, v in vec.items())[:100]
    out = {"gc": {}, "nogc": {}}
    for k in KS:
        out["gc"][k] = set().union(*[matches(s, o, p) for _, _, s, o, p in gc[:k]])
        out["nogc"][k] = set().union(*[matches(s, o, p) for _, _, p, s, o in nogc[:k]])
    return out


def ref_figures(images, mode, thr, subset="all", robot=2):
    """Mean recall over images, mean recall over predicates (absent ones 0)."""
    rec = {kind: {k: [] for k in KS} for kind in ("gc", "nogc")}
    per = {kind: {k: {p: [] for p in range(len(PREDICATES))} for k in KS}
           for kind in ("gc", "nogc")}
    for gt, pred in images:
        rels = gt[2]
        if not rels or not pred[3]:
            continue
        keep = [g for g, (s, o, _p) in enumerate(rels)
                if subset == "all" or (robot in (gt[1][s], gt[1][o])) == (subset == "robot")]
        if not keep:
            continue
        hits = ref_image(gt, pred, mode, thr)
        for kind in hits:
            for k in KS:
                rec[kind][k].append(sum(g in hits[kind][k] for g in keep) / len(keep))
                for p in range(len(PREDICATES)):
                    mine = [g for g in keep if rels[g][2] == p]
                    if mine:
                        per[kind][k][p].append(sum(g in hits[kind][k] for g in mine) / len(mine))
    recall = {kind: {k: (sum(v) / len(v) if v else None) for k, v in rec[kind].items()}
              for kind in rec}
    mean = {kind: {k: sum(sum(v) / len(v) for v in per[kind][k].values() if v) / len(PREDICATES)
                   for k in KS} for kind in per}
    return recall, mean


# ---- random cases ------------------------------------------------------------------------
def random_case(rng: random.Random, mode: str):
    n = rng.randint(2, 6)
    boxes = []
    for _ in range(n):
        x, y = rng.randint(0, 500), rng.randint(0, 300)
        boxes.append((x, y, x + 30, y + rng.choice([20, 30, 45])))  # width 31 px inclusive
    labels = [rng.randrange(len(CLASSES)) for _ in range(n)]
    pairs = [(s, o) for s in range(n) for o in range(n) if s != o]
    rels = []
    if rng.random() > 0.15:  # some images have no relations
        for s, o in rng.sample(pairs, rng.randint(1, min(6, len(pairs)))):
            rels.append((s, o, rng.randrange(len(PREDICATES))))
        if rng.random() < 0.2:
            rels.append(rels[0])  # a labelled duplicate counts twice, as in SGB
    p_boxes, p_labels, p_scores = [], [], []
    for i in range(n if mode != "sgdet" else n + rng.randint(0, 2)):
        src = boxes[i % n]
        # IoU of a 31 px wide box shifted by 10 px: 21/41 (over 0.5); by 11 px: 20/42 (under)
        dx = 0 if mode != "sgdet" else rng.choice([0, 0, 10, 11, rng.uniform(-12, 12)])
        p_boxes.append((src[0] + dx, src[1], src[2] + dx, src[3]))
        p_labels.append(labels[i % n] if rng.random() < 0.8 else rng.randrange(len(CLASSES)))
        p_scores.append(rng.choice([1.0, 0.5, 0.5, rng.random()]))  # ties
    m = len(p_boxes)
    p_rels = []
    if rng.random() > 0.1:  # some images have no predicted relations
        for _ in range(rng.randint(1, 40)):
            s, o = rng.sample(range(m), 2)
            vec = {p: rng.choice([0.1, 0.2, 0.2, round(rng.random(), 3)])
                   for p in range(len(PREDICATES))}
            p_rels.append((s, o, vec))
            if rng.random() < 0.2:
                p_rels.append((s, o, dict(vec)))  # a duplicate prediction
    return (boxes, labels, rels), (p_boxes, p_labels, p_scores, p_rels)


def as_inputs(cases):
    """The cases as annotations and a prediction set, as the command line builds them."""
    frames, raws = [], []
    for i, ((boxes, labels, rels), (pb, pl, ps, pr)) in enumerate(cases):
        ann = ImageAnnotation(filename=f"{i}.jpg", width=1000, height=1000)
        for bid, (b, lab) in enumerate(zip(boxes, labels, strict=True), 1):
            ann.boxes[bid] = Box(bid, CLASSES[lab], *b)
        for rid, (s, o, p) in enumerate(rels, 1):  # a duplicate stays, as a file may hold it
            ann.relations[rid] = Relation(rid, s + 1, PREDICATES[p], o + 1)
        frames.append((ann.filename, ann))
        vec = np.array([[v[p] for p in range(len(PREDICATES))] for _s, _o, v in pr]
                       ).reshape(-1, len(PREDICATES))
        raws.append(RawImage(ann.filename, np.array(pb, dtype=float).reshape(-1, 4),
                             np.array(pl, dtype=np.int64), np.array(ps, dtype=float),
                             np.array([(s, o) for s, o, _v in pr], dtype=np.int64).reshape(-1, 2),
                             vec.argmax(1) if len(vec) else np.zeros(0, np.int64),
                             vec.max(1) if len(vec) else np.zeros(0), vec))
    preds = prediction_set(RawFile("ours", "frame", CLASSES, PREDICATES, raws), "p.json",
                           [f for f, _a in frames], LabelSet(CLASSES, PREDICATES))
    return frames, preds


@pytest.mark.parametrize("mode", ["sgdet", "sgcls", "predcls"])
@pytest.mark.parametrize("seed", range(6))
def test_recall_and_mean_recall_equal_the_definitions_on_random_cases(mode, seed):
    rng = random.Random(1000 * seed + len(mode))
    cases = [random_case(rng, mode) for _ in range(25)]
    frames, preds = as_inputs(cases)
    ev = evaluate(frames, preds, PREDICATES, mode, 0.5)
    for subset in ("all", "robot", "other"):
        want_recall, want_mean = ref_figures(cases, mode, 0.5, subset)
        got = ev.figures(subset)
        for kind in ("gc", "nogc"):
            for k in KS:
                assert got.recall[kind][k] == pytest.approx(want_recall[kind][k]), \
                    (subset, kind, k)
                if want_recall[kind][k] is not None:
                    assert got.mean_recall[kind][k] == pytest.approx(want_mean[kind][k]), \
                        (subset, kind, k)


@pytest.mark.parametrize("mode", ["sgdet", "sgcls", "predcls"])
@pytest.mark.parametrize("budget", [1, 900, 3_000_000])
def test_sgb_output_is_scored_many_frames_at_once_with_the_same_ranks(mode, budget,
                                                                       monkeypatch):
    """SGB's complete score vectors are ranked a chunk of frames at a time (padded to common
    sizes); every frame's ranks equal the one-by-one ranking's, and the figures the
    definitions'. ``budget`` 1: one frame per chunk; 900: chunks of mixed sizes."""
    import labelimg_rel.sgg_eval_batch as batch

    monkeypatch.setattr(batch, "BUDGET", budget)
    rng = random.Random(77 + budget + len(mode))
    cases = [random_case(rng, mode) for _ in range(30)]
    frames, preds = as_inputs(cases)
    one_by_one = evaluate(frames, preds, PREDICATES, mode, 0.5)
    preds.fmt = "sgb"  # complete vectors, as SGB's reader guarantees: the batched path
    calls = []
    real = batch.ranks_batch
    monkeypatch.setattr(batch, "ranks_batch", lambda *a: calls.append(len(a[0])) or real(*a))
    import labelimg_rel.sgg_eval as sgg_eval

    monkeypatch.setattr(sgg_eval, "ranks_batch", batch.ranks_batch)
    at_once = evaluate(frames, preds, PREDICATES, mode, 0.5)
    assert sum(calls) == len(at_once.results) and (len(calls) > 1) == (budget < 10_000)
    for a, b in zip(one_by_one.results, at_once.results, strict=True):
        assert a.name == b.name
        for kind in ("gc", "nogc"):
            assert np.array_equal(a.ranks[kind], b.ranks[kind]), (a.name, kind)
    assert at_once.to_json() == one_by_one.to_json()
    want_recall, _mean = ref_figures(cases, mode, 0.5)
    assert at_once.figures().recall["gc"][50] == pytest.approx(want_recall["gc"][50])


def test_images_without_labelled_or_predicted_relations_are_counted_not_averaged():
    rng = random.Random(5)
    cases = [random_case(rng, "sgdet") for _ in range(40)]
    frames, preds = as_inputs(cases)
    ev = evaluate(frames, preds, PREDICATES)
    no_gt = sum(not gt[2] for gt, _p in cases)
    no_pred = sum(bool(gt[2]) and not p[3] for gt, p in cases)
    assert no_gt and no_pred
    assert (ev.no_labelled_relations, ev.no_predicted_relations) == (no_gt, no_pred)
    assert len(ev.results) == len(cases) - no_gt - no_pred


def test_iou_threshold_counts_pixels_inclusively():
    from labelimg_rel.sgg_eval import box_iou

    base = (0, 0, 30, 30)  # 31 x 31 px
    assert box_iou([base], [(10, 0, 40, 30)])[0, 0] == pytest.approx(21 / 41)  # >= 0.5
    assert box_iou([base], [(11, 0, 41, 30)])[0, 0] == pytest.approx(20 / 42)  # < 0.5
    assert ref_iou(base, (10, 0, 40, 30)) == pytest.approx(21 / 41)


# ---- SGB's own evaluator, read from a fetched snapshot when one is on this machine ----------
SGB_REPO = os.environ.get("LABELIMG_REL_SGB_REPO",
                          "/work/.mirror/KaihuaTang+Scene-Graph-Benchmark.pytorch/repo")


def _sgb_source(path: str) -> str | None:
    try:
        out = subprocess.run(["git", f"--git-dir={SGB_REPO}", "show", f"HEAD:{path}"],
                             capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout if out.returncode == 0 else None


def _without_imports(source: str) -> str:
    """SGB's module minus its imports (torch, pycocotools, its package): the numpy it
    evaluates with runs as written; the few helpers it imports are given to it below."""
    tree = ast.parse(source)
    tree.body = [n for n in tree.body if not isinstance(n, (ast.Import, ast.ImportFrom))]
    return ast.unparse(tree)


class _Field:
    """What SGB calls on a tensor field: .long().detach().cpu().numpy()."""

    def __init__(self, a):
        self.a = np.asarray(a)

    def long(self):
        return _Field(self.a.astype(np.int64))

    def detach(self):
        return self

    def cpu(self):
        return self

    def numpy(self):
        return self.a


class _BoxList:
    def __init__(self, boxes, **fields):
        self.bbox, self.fields = _Field(np.asarray(boxes, dtype=float).reshape(-1, 4)), fields

    def convert(self, _mode):
        return self

    def get_field(self, name):
        return _Field(self.fields[name])


def _boxlist_iou(a, b):
    """SGB's boxlist_iou in numpy: inclusive pixels (TO_REMOVE = 1)."""
    a, b = np.asarray(a, float).reshape(-1, 4), np.asarray(b, float).reshape(-1, 4)
    area = lambda x: (x[:, 2] - x[:, 0] + 1) * (x[:, 3] - x[:, 1] + 1)  # noqa: E731
    lt, rb = np.maximum(a[:, None, :2], b[:, :2]), np.minimum(a[:, None, 2:], b[:, 2:])
    wh = np.clip(rb - lt + 1, 0, None)
    inter = wh[..., 0] * wh[..., 1]
    return inter / (area(a)[:, None] + area(b) - inter)


def _load_sgb():
    sgg, vg, misc = (_sgb_source(f"maskrcnn_benchmark/{p}") for p in (
        "data/datasets/evaluation/vg/sgg_eval.py", "data/datasets/evaluation/vg/vg_eval.py",
        "utils/miscellaneous.py"))
    if not (sgg and vg and misc):
        return None
    ns = {"np": np, "reduce": functools.reduce, "ABC": abc.ABC,
          "abstractmethod": abc.abstractmethod}
    helpers = ast.parse(misc)
    helpers.body = [n for n in helpers.body if isinstance(n, ast.FunctionDef)
                    and n.name in ("intersect_2d", "argsort_desc")]
    exec(compile(helpers, "sgb:miscellaneous.py", "exec"), ns)
    ns["bbox_overlaps"] = _boxlist_iou
    exec(compile(_without_imports(sgg), "sgb:sgg_eval.py", "exec"), ns)
    exec(compile(_without_imports(vg), "sgb:vg_eval.py", "exec"), ns)
    return ns


@pytest.mark.parametrize("mode", ["sgdet", "sgcls", "predcls"])
def test_figures_equal_sgb_evaluator_run_from_its_own_source(mode):
    """SGB's SGRecall / SGNoGraphConstraintRecall / SGMeanRecall and its per-image driver,
    executed from the fetched repository (skipped where no snapshot is on this machine)."""
    sgb = _load_sgb()
    if sgb is None:
        pytest.skip(f"no Scene-Graph-Benchmark snapshot at {SGB_REPO}")
    rng = random.Random(77 + len(mode))
    cases = []
    for _ in range(30):
        gt, (pb, pl, ps, pr) = random_case(rng, mode)
        ps = [rng.random() for _ in ps]  # no ties: SGB's quicksort orders ties its own way
        pr = [(s, o, {p: rng.random() for p in v}) for s, o, v in pr]
        cases.append((gt, (pb, pl, ps, pr)))
    frames, preds = as_inputs(cases)
    ours = evaluate(frames, preds, PREDICATES, mode, 0.5)
    result: dict = {}
    names = ["__background__", *PREDICATES]
    ev = {"eval_recall": sgb["SGRecall"](result),
          "eval_nog_recall": sgb["SGNoGraphConstraintRecall"](result),
          "eval_zeroshot_recall": sgb["SGZeroShotRecall"](result),
          "eval_ng_zeroshot_recall": sgb["SGNGZeroShotRecall"](result),
          "eval_pair_accuracy": sgb["SGPairAccuracy"](result),
          "eval_mean_recall": sgb["SGMeanRecall"](result, len(names), names),
          "eval_ng_mean_recall": sgb["SGNGMeanRecall"](result, len(names), names)}
    for e in ev.values():
        e.register_container(mode)
    glob = {"zeroshot_triplet": np.zeros((0, 3), np.int64), "result_dict": result, "mode": mode,
            "multiple_preds": False, "num_rel_category": len(names), "iou_thres": 0.5,
            "attribute_on": False, "num_attributes": 0}
    for (boxes, labels, rels), (pb, pl, ps, pr) in cases:
        # SGB's relation head hands the evaluator its pairs sorted by triple score.
        vec = np.array([[0.0] + [v[p] for p in range(len(PREDICATES))] for _s, _o, v in pr]
                       ).reshape(-1, len(names))
        triple = np.array([vec[r, 1:].max() * ps[s] * ps[o] for r, (s, o, _v) in enumerate(pr)])
        order = np.argsort(-triple, kind="stable")
        gt = _BoxList(boxes, labels=np.array(labels) + 1, relation_tuple=np.array(
            [(s, o, p + 1) for s, o, p in rels], dtype=np.int64).reshape(-1, 3))
        pred = _BoxList(pb, pred_labels=np.array(pl) + 1, pred_scores=np.array(ps, float),
                        rel_pair_idxs=np.array([(s, o) for s, o, _v in pr]).reshape(-1, 2)[order],
                        pred_rel_scores=vec[order])
        sgb["evaluate_relation_of_one_image"](gt, pred, glob, ev)
    ev["eval_mean_recall"].calculate_mean_recall(mode)
    ev["eval_ng_mean_recall"].calculate_mean_recall(mode)
    got = ours.figures("all")
    for k in KS:
        assert got.recall["gc"][k] == pytest.approx(np.mean(result[mode + "_recall"][k]))
        assert got.recall["nogc"][k] == pytest.approx(np.mean(result[mode + "_recall_nogc"][k]))
        assert got.mean_recall["gc"][k] == pytest.approx(result[mode + "_mean_recall"][k])
        assert got.mean_recall["nogc"][k] == pytest.approx(result[mode + "_ng_mean_recall"][k])
        for i, p in enumerate(PREDICATES):
            want = result[mode + "_mean_recall_list"][k][i]
            assert (got.per_predicate["gc"][p][k] or 0.0) == pytest.approx(want)
    assert len(result[mode + "_recall"][20]) == len(ours.results)
