"""Geometric predicates between boxes, vectorised over all ordered pairs (numpy).

Rule for the default predicate set: the predicate of A relative to B follows the dominant axis of
the offset between the box centres, in image coordinates (y grows downwards). ``|dx| >= |dy|``
picks the horizontal axis (so an exact diagonal counts as left/right); A "left of" B when A's
centre is further left. Boxes with identical centres have no predicate (None).

Overlapping boxes are not special-cased: a box inside another still gets the predicate of its
centre offset, which is what annotators of the feeding scenes chose (a spoon over a container is
"above" it). Only the four default predicates have a geometric meaning; other predicate sets get
no suggestions and no geometry check.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .model import Box, ImageAnnotation

LEFT, RIGHT, ABOVE, BELOW = "left of", "right of", "above", "below"
DEFAULT_INVERSES: dict[str, str] = {LEFT: RIGHT, RIGHT: LEFT, ABOVE: BELOW, BELOW: ABOVE}
GEOMETRIC = frozenset(DEFAULT_INVERSES)


def centres(boxes: Sequence[Box]) -> np.ndarray:
    arr = np.array([b.rect for b in boxes], dtype=np.float64).reshape(-1, 4)
    return np.stack([(arr[:, 0] + arr[:, 2]) / 2, (arr[:, 1] + arr[:, 3]) / 2], axis=1)


def predicate_matrix(boxes: Sequence[Box]) -> np.ndarray:
    """``out[i, j]`` is the predicate of box i relative to box j ('' on the diagonal / ties)."""
    return point_predicate_matrix(centres(boxes))


def point_predicate_matrix(c: np.ndarray) -> np.ndarray:
    """The same rule for arbitrary reference points (N, 2), e.g. a robot's end effector."""
    dx = c[:, None, 0] - c[None, :, 0]
    dy = c[:, None, 1] - c[None, :, 1]
    horizontal = np.abs(dx) >= np.abs(dy)
    out = np.where(horizontal, np.where(dx < 0, LEFT, RIGHT), np.where(dy < 0, ABOVE, BELOW))
    out = out.astype(object)
    out[(dx == 0) & (dy == 0)] = ""
    return out


def predicate_between(a: Box, b: Box) -> str | None:
    return predicate_matrix([a, b])[0, 1] or None


def _pairs(boxes: Sequence[Box], skip: set[tuple[int, int]] | frozenset = frozenset()
           ) -> list[tuple[int, str, int]]:
    """Vectorised: 300 boxes are 89,700 ordered pairs, too many for a Python double loop."""
    if len(boxes) < 2:
        return []
    mat = predicate_matrix(boxes)
    ids = [b.id for b in boxes]
    keep = mat != ""
    if skip:
        pos = {bid: i for i, bid in enumerate(ids)}
        rows = [(pos[s], pos[o]) for s, o in skip if s in pos and o in pos]
        if rows:
            r, c = zip(*rows, strict=True)
            keep[list(r), list(c)] = False
    ii, jj = np.nonzero(keep)
    preds = mat[ii, jj].tolist()
    return [(ids[i], p, ids[j]) for i, p, j in zip(ii.tolist(), preds, jj.tolist(), strict=True)]


def all_pair_relations(boxes: Sequence[Box]) -> list[tuple[int, str, int]]:
    """(subject id, predicate, object id) for every ordered pair that has a geometric predicate."""
    return _pairs(boxes)


def suggest_missing(ann: ImageAnnotation) -> list[tuple[int, str, int]]:
    """A geometric predicate for every ordered pair of boxes that has no relation yet."""
    return _pairs(list(ann.boxes.values()), ann.related_pairs())
