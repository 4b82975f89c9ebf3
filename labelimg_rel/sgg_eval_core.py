"""The data SGB's scoring rules work on, shared by the one-by-one and the batched ranking."""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

KS = (20, 50, 100)
NOGC_TOP = 100  # SGB keeps the 100 best (pair, predicate) candidates without the constraint
NEVER = np.iinfo(np.int64).max  # the rank of a labelled triple no prediction matches


@dataclass
class GroundTruth:
    boxes: np.ndarray  # (N, 4)
    labels: np.ndarray  # (N,) class ids
    rels: np.ndarray  # (G, 3) subject index, object index, predicate id


@dataclass
class Predicted:
    boxes: np.ndarray  # (M, 4) frame pixels
    labels: np.ndarray  # (M,) class ids
    scores: np.ndarray  # (M,)
    pairs: np.ndarray  # (R, 2)
    rel_labels: np.ndarray  # (R,) predicate ids
    rel_scores: np.ndarray  # (R,)
    rel_all: np.ndarray | None  # (R, P) scores per predicate id, NaN where not given
    complete: bool = False  # rel_all has no NaN (SGB's output): no masking needed


class EvalRecord(NamedTuple):
    """What scoring reads of a frame's annotation: the fields of its VG record (``VGRecord``)
    that scoring uses, without the JSON text the export encodes (``eval_labels.py``)."""

    width: int
    height: int
    labels: list[str]
    boxes: list[tuple[int, int, int, int]]  # x, y, w, h
    predicates: list[str]
    pairs: list[tuple[int, int]]  # subject, object as indices into boxes
