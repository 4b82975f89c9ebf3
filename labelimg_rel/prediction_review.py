"""Where a model and a frame's labels disagree, as rows a reviewer can act on (Qt-free).

A predicted box stands for the labelled box of its label that it overlaps most (IoU >= 0.5,
SGB's +1 pixel convention). Three kinds of row:

* ``missing``: a predicted triple above the relation threshold between two labelled boxes that
  has no labelled relation (a possible missing label);
* ``low``: a labelled triple the model misses or scores under the threshold (a possible label
  error, or a model miss);
* ``box``: a predicted box above the box threshold that no labelled box overlaps (a possible
  missing box).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import ImageAnnotation
from .predictions import FramePrediction
from .sgg_eval import box_iou

MATCH_IOU = 0.5


@dataclass
class Disagreement:
    kind: str  # "missing", "low", "box"
    text: str
    score: float | None
    box_ids: tuple[int, ...] = ()
    relation_id: int | None = None  # "low": the labelled relation
    triple: tuple[int, str, int] | None = None  # "missing": the predicted triple, by box ids
    pred_box: int | None = None  # "box": the predicted box's index


def match_boxes(ann: ImageAnnotation, frame: FramePrediction) -> list[int | None]:
    """For each predicted box, the id of the labelled box it stands for, or None."""
    ids = list(ann.boxes)
    if not ids or not len(frame.boxes):
        return [None] * len(frame.boxes)
    overlap = box_iou(frame.boxes, np.array([ann.boxes[b].rect for b in ids], dtype=float))
    out: list[int | None] = []
    for i, label in enumerate(frame.labels):
        same = np.array([ann.boxes[b].label == label for b in ids])
        row = np.where(same, overlap[i], -1.0)
        j = int(row.argmax())
        out.append(ids[j] if row[j] >= MATCH_IOU else None)
    return out


def _name(ann: ImageAnnotation, bid: int) -> str:
    return f"{ann.boxes[bid].label} #{bid}"


def disagreements(ann: ImageAnnotation, frame: FramePrediction, box_threshold: float,
                  rel_threshold: float, order: list[str]) -> list[Disagreement]:
    """The rows for one labelled frame, strongest first within each kind."""
    matched = match_boxes(ann, frame)
    labelled = {r.key for r in ann.relations.values()}
    best: dict[tuple[int, str, int], float] = {}  # predicted triple on labelled boxes -> score
    pair_rows: dict[tuple[int, int], list[int]] = {}
    for r, (ps, po) in enumerate(frame.pairs):
        s, o = matched[int(ps)], matched[int(po)]
        if s is None or o is None or s == o:
            continue
        pair_rows.setdefault((s, o), []).append(r)
        key = (s, frame.predicates[r], o)
        best[key] = max(best.get(key, 0.0), float(frame.rel_scores[r]))
    rows = [Disagreement("missing", f"possible missing label: {_name(ann, s)} {p} "
                                    f"{_name(ann, o)} (model {sc:.2f})", sc, (s, o),
                         triple=(s, p, o))
            for (s, p, o), sc in best.items() if sc >= rel_threshold and (s, p, o) not in labelled]
    rows.sort(key=lambda d: -(d.score or 0.0))
    low = []
    for rel in ann.relations.values():
        got = [frame.score_of(r, rel.predicate, order)
               for r in pair_rows.get((rel.subject_id, rel.object_id), [])]
        score = max((g for g in got if g is not None), default=None)
        if score is not None and score >= rel_threshold:
            continue
        rs = pair_rows.get((rel.subject_id, rel.object_id), [])
        prefer = max(rs, key=lambda r: frame.rel_scores[r]) if rs else None
        why = ("model scores it " + (f"{score:.2f}" if score is not None else "below its top")
               if rs else "model misses it")
        if prefer is not None and frame.predicates[prefer] != rel.predicate:
            why += f"; it says '{frame.predicates[prefer]}' ({frame.rel_scores[prefer]:.2f})"
        low.append(Disagreement("low", f"possible label error: {_name(ann, rel.subject_id)} "
                                       f"{rel.predicate} {_name(ann, rel.object_id)}: {why}",
                                score, (rel.subject_id, rel.object_id), relation_id=rel.id))
    low.sort(key=lambda d: d.score or 0.0)
    boxes = []
    if len(frame.boxes) and ann.boxes:
        overlap = box_iou(frame.boxes, np.array([b.rect for b in ann.boxes.values()], float))
        free = overlap.max(1) < MATCH_IOU
    else:
        free = np.ones(len(frame.boxes), dtype=bool)
    for i in np.flatnonzero(free & (frame.scores >= box_threshold)):
        boxes.append(Disagreement("box", f"possible missing box: {frame.labels[i]} "
                                         f"(model {frame.scores[i]:.2f})",
                                  float(frame.scores[i]), pred_box=int(i)))
    return rows + low + boxes
