"""Scene-graph recall as Scene-Graph-Benchmark (SGB) computes it, on our labels.

The rules (SGB's ``sgg_eval.py`` / ``vg_eval.py``, after Neural-MOTIFS), restated:

* A predicted triple matches a labelled one when subject label, predicate and object label are
  equal and, in sgdet, both boxes reach IoU >= 0.5 (IoU counts pixels inclusively: widths and
  heights get +1, as SGB's ``boxlist_iou``). In sgcls/predcls the model was given the labelled
  boxes; a predicted box stands for the labelled box it overlaps most (and, in predcls, takes
  its label).
* Graph constraint: each predicted pair carries its best non-background predicate; pairs are
  ranked by relation score x subject score x object score (SGB's post-processor). No graph
  constraint: every (pair, predicate) is a candidate, ranked by predicate score x both object
  scores (object scores are 1 in predcls), and the top 100 are kept. Ties keep file order.
* Recall@K of an image: labelled triples matched by any of the top K / labelled triples. The
  figure is the mean over images; images without labelled or without predicted relations are
  left out (they are counted, not averaged).
* Mean recall@K: per predicate, the mean over images where it is labelled of that image's
  recall of it; then the mean over every predicate of the set, 0 for one never labelled.

Each figure is also split into relations that involve the robot and those that do not.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from itertools import chain

import numpy as np

from .formats.vg import VGRecord
from .model import ImageAnnotation
from .predictions import PredictionSet
from .sgg_eval_batch import chunks, ranks_batch
from .sgg_eval_core import KS, NEVER, NOGC_TOP, EvalRecord, GroundTruth, Predicted

__all__ = ["KS", "NEVER", "NOGC_TOP", "EvalRecord", "GroundTruth", "Predicted", "evaluate",
           "box_iou"]

# A frame's labels as scoring takes them: the annotation, its VG record (the export's fast
# VOC reading) or the EvalRecord of eval's own reading (the same fields).
Labels = ImageAnnotation | VGRecord | EvalRecord
Record = VGRecord | EvalRecord

MODES = ("sgdet", "sgcls", "predcls")
SUBSETS = ("all", "robot", "other")


def box_iou(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(len(a), len(b)) IoU of xyxy boxes with SGB's +1 pixel convention."""
    a, b = np.asarray(a, dtype=np.float64).reshape(-1, 4), np.asarray(b, np.float64).reshape(-1, 4)
    area_a = (a[:, 2] - a[:, 0] + 1) * (a[:, 3] - a[:, 1] + 1)
    area_b = (b[:, 2] - b[:, 0] + 1) * (b[:, 3] - b[:, 1] + 1)
    lt = np.maximum(a[:, None, :2], b[None, :, :2])
    rb = np.minimum(a[:, None, 2:], b[None, :, 2:])
    wh = np.clip(rb - lt + 1, 0, None)
    inter = wh[..., 0] * wh[..., 1]
    return inter / (area_a[:, None] + area_b[None, :] - inter)


def _first(match: np.ndarray) -> np.ndarray:
    """(G,) the rank of the first prediction matching each labelled triple, or NEVER."""
    if not match.shape[1]:
        return np.full(match.shape[0], NEVER, dtype=np.int64)
    return np.where(match.any(1), match.argmax(1), NEVER)


def image_ranks(gt: GroundTruth, pred: Predicted, mode: str = "sgdet", iou: float = 0.5,
                n_predicates: int | None = None) -> dict[str, np.ndarray]:
    """For "gc" and "nogc", (G,): the rank of the first top-ranked prediction that matches
    each labelled triple (NEVER if none does); it is recalled at K when its rank is < K."""
    pb, pl = pred.boxes, pred.labels
    if mode != "sgdet" and len(pb) and len(gt.boxes):
        overlap = box_iou(pb, gt.boxes)
        best, good = overlap.argmax(1), overlap.max(1) >= iou
        pb = pb.copy()
        pb[good] = gt.boxes[best[good]]
        if mode == "predcls":
            pl = pl.copy()
            pl[good] = gt.labels[best[good]]
    gs, go, gp = gt.rels[:, 0], gt.rels[:, 1], gt.rels[:, 2]
    ps, po = pred.pairs[:, 0], pred.pairs[:, 1]
    overlap = box_iou(gt.boxes, pb)
    good = overlap >= iou
    same = gt.labels[:, None] == pl[None, :]
    ok_box = good & same  # (N_gt, N_pred): a labelled box found by a predicted one
    pair_ok = ok_box[gs[:, None], ps[None, :]] & ok_box[go[:, None], po[None, :]]  # (G, R)
    if pred.rel_all is not None:
        filled = pred.rel_all if pred.complete else \
            np.where(np.isnan(pred.rel_all), -np.inf, pred.rel_all)
        best_pred = filled.argmax(1)
        best_score = filled[np.arange(len(best_pred)), best_pred]
    else:
        best_pred, best_score = pred.rel_labels, pred.rel_scores
    triple = best_score * pred.scores[ps] * pred.scores[po]
    order = np.argsort(-triple, kind="stable")[:max(KS)]
    gc = pair_ok[:, order] & (gp[:, None] == best_pred[order][None, :])
    obj = np.ones(len(pl)) if mode == "predcls" else pred.scores
    per_pair = obj[ps] * obj[po]
    if pred.rel_all is not None:
        cand = per_pair[:, None] * pred.rel_all
    else:
        width = n_predicates or (int(pred.rel_labels.max()) + 1 if len(pred.rel_labels) else 1)
        cand = np.full((len(ps), width), np.nan)
        cand[np.arange(len(ps)), pred.rel_labels] = per_pair * pred.rel_scores
    flat = cand.ravel()
    if pred.rel_all is not None and pred.complete:
        top = np.argsort(-flat, kind="stable")[:NOGC_TOP]
    else:
        valid = np.flatnonzero(~np.isnan(flat))
        top = valid[np.argsort(-flat[valid], kind="stable")[:NOGC_TOP]]
    rows, preds = np.divmod(top, cand.shape[1])
    nogc = pair_ok[:, rows] & (gp[:, None] == preds[None, :])
    return {"gc": _first(gc), "nogc": _first(nogc)}


def image_hits(gt: GroundTruth, pred: Predicted, mode: str = "sgdet", iou: float = 0.5,
               n_predicates: int | None = None) -> dict[str, dict[int, np.ndarray]]:
    """For "gc" and "nogc", K -> (G,) bool: which labelled triples the top K match."""
    ranks = image_ranks(gt, pred, mode, iou, n_predicates)
    return {kind: {k: r < k for k in KS} for kind, r in ranks.items()}


@dataclass
class ImageResult:
    name: str
    predicates: np.ndarray  # (G,) labelled predicate ids
    robot: np.ndarray  # (G,) bool: the triple involves the robot
    ranks: dict[str, np.ndarray]  # "gc"/"nogc" -> (G,) rank of the first match (image_ranks)

    def recall(self, kind: str = "gc", k: int = 50) -> float:
        return float((self.ranks[kind] < k).mean())


@dataclass
class Figures:
    """One subset's figures; None where no image contributed."""

    images: int
    relations: int
    recall: dict[str, dict[int, float | None]]  # "gc"/"nogc" -> K -> R@K
    mean_recall: dict[str, dict[int, float | None]]  # over every predicate of the set
    mean_recall_present: dict[str, dict[int, float | None]]  # over labelled predicates only
    per_predicate: dict[str, dict[str, dict[int, float | None]]]  # kind -> predicate -> K

    def to_json(self) -> dict:
        def keyed(d: dict[int, float | None]) -> dict[str, float | None]:
            return {f"@{k}": v for k, v in d.items()}

        return {"images": self.images, "relations": self.relations,
                **{f"{name}_{kind}": keyed(table[kind])
                   for name, table in (("recall", self.recall), ("mean_recall", self.mean_recall),
                                       ("mean_recall_present", self.mean_recall_present))
                   for kind in ("gc", "nogc")},
                "per_predicate": {kind: {p: keyed(v) for p, v in per.items()}
                                  for kind, per in self.per_predicate.items()}}


def figures(results: list[ImageResult], predicates: list[str], subset: str = "all") -> Figures:
    """Averages as SGB takes them, over the relations of ``subset`` ("all", "robot", "other");
    all images at once (per-image and per-(image, predicate) sums by bincount)."""
    recall: dict[str, dict[int, float | None]] = {"gc": {}, "nogc": {}}
    mean: dict[str, dict[int, float | None]] = {"gc": {}, "nogc": {}}
    present: dict[str, dict[int, float | None]] = {"gc": {}, "nogc": {}}
    per: dict[str, dict[str, dict[int, float | None]]] = {
        kind: {p: {} for p in predicates} for kind in ("gc", "nogc")}
    n_images, n_pred = len(results), max(len(predicates), 1)
    if results:
        img = np.repeat(np.arange(n_images), [len(r.robot) for r in results])
        pred = np.concatenate([r.predicates for r in results])
        robot = np.concatenate([r.robot for r in results])
        keep = robot if subset == "robot" else ~robot if subset == "other" \
            else np.ones(len(robot), dtype=bool)
        img, pred = img[keep], pred[keep]
    else:
        keep = img = pred = np.zeros(0, dtype=np.int64)
    count = np.bincount(img, minlength=n_images)
    used = count > 0
    cell = img * n_pred + pred
    cell_count = np.bincount(cell, minlength=n_images * n_pred).reshape(n_images, n_pred)
    cell_used = cell_count > 0
    images_per_pred = cell_used.sum(0)
    for kind in ("gc", "nogc"):
        ranks = np.concatenate([r.ranks[kind] for r in results])[keep] if results \
            else np.zeros(0, dtype=np.int64)
        for k in KS:
            hit = (ranks < k).astype(np.float64)
            hits = np.bincount(img, weights=hit, minlength=n_images)
            recall[kind][k] = float((hits[used] / count[used]).mean()) if used.any() else None
            cell_hits = np.bincount(cell, weights=hit,
                                    minlength=n_images * n_pred).reshape(n_images, n_pred)
            ratio = np.divide(cell_hits, cell_count, out=np.zeros(cell_count.shape),
                              where=cell_used)
            by_pred = ratio.sum(0)
            values = []
            for i, p in enumerate(predicates):
                v = float(by_pred[i] / images_per_pred[i]) if images_per_pred[i] else None
                per[kind][p][k] = v
                values.append(v)
            shown = [v for v in values if v is not None]
            mean[kind][k] = (sum(shown) / len(values)) if values and used.any() else None
            present[kind][k] = float(np.mean(shown)) if shown else None
    return Figures(int(used.sum()), int(count.sum()), recall, mean, present, per)


@dataclass
class Evaluation:
    mode: str
    iou: float
    predicates: list[str]  # the set mean recall averages over
    results: list[ImageResult] = field(default_factory=list)
    labelled: int = 0  # frames with an annotation
    no_labelled_relations: int = 0
    no_predicted_relations: int = 0  # with labelled relations, but none predicted
    not_predicted: int = 0  # of those, the predictions do not name the frame at all

    _cache: dict[tuple[str, int], Figures] = field(default_factory=dict, repr=False,
                                                   compare=False)

    def figures(self, subset: str = "all") -> Figures:
        """Computed once per subset (the report, JSON and the window all ask)."""
        key = (subset, len(self.results))
        if key not in self._cache:
            self._cache[key] = figures(self.results, self.predicates, subset)
        return self._cache[key]

    def to_json(self) -> dict:
        return {"mode": self.mode, "iou": self.iou,
                "images": {"labelled": self.labelled, "evaluated": len(self.results),
                           "no_labelled_relations": self.no_labelled_relations,
                           "no_predicted_relations": self.no_predicted_relations,
                           "not_in_predictions": self.not_predicted},
                "predicates": self.predicates,
                **{s: self.figures(s).to_json() for s in SUBSETS}}


class Vocabulary:
    """Names -> ids shared by labels and predictions (the prediction file's order first, so
    its score vectors' columns are the first predicate ids)."""

    def __init__(self, names: Iterable[str] = ()) -> None:
        self.ids: dict[str, int] = {}
        for n in names:
            self.id(n)

    def id(self, name: str) -> int:
        return self.ids.setdefault(name, len(self.ids))

    def names(self) -> list[str]:
        return list(self.ids)


def ground_truth(ann: Labels, classes: Vocabulary, predicates: Vocabulary) -> GroundTruth:
    """The labels as SGB's arrays: from an annotation, or from a record (VGRecord or
    EvalRecord: 4x quicker to read on 10,000 files; the same boxes and relations)."""
    if not isinstance(ann, ImageAnnotation):
        boxes = np.array(ann.boxes, dtype=np.float64).reshape(-1, 4)
        boxes[:, 2:] += boxes[:, :2]  # x, y, w, h -> xyxy
        cid, pid = classes.ids, predicates.ids  # a dict look-up per name, not a call
        labels = np.array([cid[lab] if lab in cid else classes.id(lab) for lab in ann.labels],
                          dtype=np.int64)
        rels = np.array([(s, o, pid[p] if p in pid else predicates.id(p)) for (s, o), p in
                         zip(ann.pairs, ann.predicates, strict=True)],
                        dtype=np.int64).reshape(-1, 3)
        return GroundTruth(boxes, labels, rels)
    ids = list(ann.boxes)
    row = {bid: i for i, bid in enumerate(ids)}
    boxes = np.array([ann.boxes[b].rect for b in ids], dtype=np.float64).reshape(-1, 4)
    labels = np.array([classes.id(ann.boxes[b].label) for b in ids], dtype=np.int64)
    rels = np.array([(row[r.subject_id], row[r.object_id], predicates.id(r.predicate))
                     for r in ann.relations.values()], dtype=np.int64).reshape(-1, 3)
    return GroundTruth(boxes, labels, rels)


def ground_truths(records: Sequence[Record], classes: Vocabulary, predicates: Vocabulary
                  ) -> list[GroundTruth]:
    """``ground_truth`` of each record, all at once: three numpy conversions for the lot
    instead of three per frame. Names get their ids in the same order as one by one."""
    cid, pid = classes.ids, predicates.ids
    labels = np.array([cid[lab] if lab in cid else classes.id(lab)
                       for r in records for lab in r.labels], dtype=np.int64)
    rel_ids = np.array([pid[p] if p in pid else predicates.id(p)
                        for r in records for p in r.predicates], dtype=np.int64)
    boxes = np.fromiter(chain.from_iterable(chain.from_iterable(r.boxes for r in records)),
                        dtype=np.float64).reshape(-1, 4)
    boxes[:, 2:] += boxes[:, :2]  # x, y, w, h -> xyxy
    pairs = np.fromiter(chain.from_iterable(chain.from_iterable(r.pairs for r in records)),
                        dtype=np.int64).reshape(-1, 2)
    rels = np.column_stack([pairs, rel_ids]) if len(pairs) else np.zeros((0, 3), np.int64)
    out, b, g = [], 0, 0
    for r in records:
        nb, ng = len(r.labels), len(r.pairs)
        out.append(GroundTruth(boxes[b:b + nb], labels[b:b + nb], rels[g:g + ng]))
        b, g = b + nb, g + ng
    return out


def _ranked(jobs: list[tuple[str, GroundTruth, Predicted]], mode: str, iou: float,
            n_predicates: int) -> Iterator[tuple[str, GroundTruth, dict[str, np.ndarray]]]:
    """Each job's ranks, in order: SGB's complete score vectors many frames at a time
    (``sgg_eval_batch``, the same ranks), anything else one frame at a time."""
    if jobs and all(p.complete and p.rel_all is not None for _n, _g, p in jobs):
        sizes = [(len(g.boxes), len(g.rels), len(p.boxes), len(p.pairs),
                  p.rel_all.shape[1] if p.rel_all is not None else 0) for _n, g, p in jobs]
        for part in chunks(sizes):
            chunk = jobs[part]
            ranks = ranks_batch([g for _n, g, _p in chunk], [p for _n, _g, p in chunk], mode,
                                iou)
            for (name, gt, _p), r in zip(chunk, ranks, strict=True):
                yield name, gt, r
        return
    for name, gt, pred in jobs:
        yield name, gt, image_ranks(gt, pred, mode, iou, n_predicates)


def evaluate(frames: Iterable[tuple[str, Labels]], preds: PredictionSet,
             predicate_set: list[str], mode: str = "sgdet", iou: float = 0.5,
             robot_label: str = "robot manipulator") -> Evaluation:
    """Score ``preds`` against the labelled ``frames`` (name, annotation or record)."""
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}")
    classes, predicates = Vocabulary(preds.classes), Vocabulary(preds.predicates)
    for p in predicate_set:
        predicates.id(p)
    n_file_predicates = len(preds.predicates)
    complete = preds.fmt == "sgb"  # its reader checked every score is a finite number
    ev = Evaluation(mode, iou, list(predicate_set))
    jobs: list[tuple[str, GroundTruth, Predicted]] = []
    kept: list[tuple[str, Labels]] = []
    for name, ann in frames:
        ev.labelled += 1
        if not (ann.relations if isinstance(ann, ImageAnnotation) else ann.pairs):
            ev.no_labelled_relations += 1
            continue
        kept.append((name, ann))
    records = [ann for _name, ann in kept if not isinstance(ann, ImageAnnotation)]
    gts = ground_truths(records, classes, predicates) if len(records) == len(kept) else \
        [ground_truth(ann, classes, predicates) for _name, ann in kept]
    for (name, ann), gt in zip(kept, gts, strict=True):
        raw = preds.images.get(name)
        if raw is None or not len(raw.rel_pairs):
            ev.no_predicted_relations += 1
            ev.not_predicted += raw is None
            continue
        jobs.append((name, gt, Predicted(
            preds.frame_boxes(raw, ann.width, ann.height), raw.box_labels, raw.box_scores,
            raw.rel_pairs, raw.rel_labels, raw.rel_scores, raw.rel_all, complete)))
    robot_id = classes.ids.get(robot_label, -1)
    for name, gt, ranks in _ranked(jobs, mode, iou, max(n_file_predicates, 1)):
        robot = (gt.labels[gt.rels[:, 0]] == robot_id) | (gt.labels[gt.rels[:, 1]] == robot_id)
        ev.results.append(ImageResult(name, gt.rels[:, 2], robot, ranks))
    known = set(ev.predicates)
    ev.predicates += [p for p in predicates.names() if p not in known
                      and any((r.predicates == predicates.ids[p]).any() for r in ev.results)]
    # Figures index predicates by id; keep the set's order but look ids up by name.
    order = [predicates.ids[p] for p in ev.predicates]
    remap = np.full(len(predicates.ids), -1, dtype=np.int64)
    remap[order] = np.arange(len(order))
    for r in ev.results:
        r.predicates = remap[r.predicates]
    return ev
