"""Geometric predicates between boxes, vectorised over all ordered pairs (numpy).

Rule: the spatial predicate of A relative to B follows the dominant axis of the offset between
the box centres, in image coordinates (y grows downwards). ``|dx| >= |dy|`` picks the horizontal
axis (so an exact diagonal counts as left/right); A "left of" B when A's centre is further left.
Boxes with identical centres have no predicate (None).

Overlapping boxes are not special-cased: a box inside another still gets the predicate of its
centre offset, which is what annotators of the feeding scenes chose (a spoon over a container is
"above" it).

Only left of / right of / above / below have a geometric meaning. A predicate set is *mapped by
name* (:class:`SpatialNames`): its own spelling of each of the four ("Left_of", "to the left of"
and "left" all mean left of) is what suggestions write and what the geometry check compares; a
pair whose layout calls for a predicate the set lacks gets no suggestion (a vertical pair gets
nothing from a set with only left of / right of), and a set with none of the four gets none.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from .model import Box, ImageAnnotation, LabelSet

LEFT, RIGHT, ABOVE, BELOW = "left of", "right of", "above", "below"
DEFAULT_INVERSES: dict[str, str] = {LEFT: RIGHT, RIGHT: LEFT, ABOVE: BELOW, BELOW: ABOVE}
GEOMETRIC = frozenset(DEFAULT_INVERSES)
# Names (after normalize_name) that mean one of the four.
_ALIASES: dict[str, str] = {
    LEFT: LEFT, "to the left of": LEFT, "left": LEFT,
    RIGHT: RIGHT, "to the right of": RIGHT, "right": RIGHT,
    ABOVE: ABOVE, BELOW: BELOW,
}


def normalize_name(predicate: str) -> str:
    """Case, '_'/'-' and repeated spaces do not change what a predicate name means."""
    return " ".join(predicate.lower().replace("_", " ").replace("-", " ").split())


def geometric_meaning(predicate: str) -> str | None:
    """Which of the four a predicate name means, by name alone (None: not spatial)."""
    return _ALIASES.get(normalize_name(predicate))


@dataclass(frozen=True)
class SpatialNames:
    """A predicate set's spelling of each geometric predicate it contains."""

    spelling: dict[str, str]  # canonical ("left of") -> the set's name ("Left_of")

    def meaning(self, predicate: str) -> str | None:
        """The canonical geometric predicate a name of this set means, else None."""
        canon = geometric_meaning(predicate)
        return canon if canon is not None and self.spelling.get(canon) == predicate else None

    @property
    def missing(self) -> list[str]:
        return [p for p in (LEFT, RIGHT, ABOVE, BELOW) if p not in self.spelling]

    def note(self) -> str | None:
        """One line for the user when suggestions are limited by the set, else None."""
        if not self.spelling:
            return "the predicate set has none of left of/right of/above/below: no suggestions"
        if self.missing:
            return (f"the predicate set has no {'/'.join(self.missing)}: pairs laid out that way "
                    "get no suggestion")
        return None


DEFAULT_NAMES = SpatialNames({p: p for p in (LEFT, RIGHT, ABOVE, BELOW)})


def spatial_names(labels: LabelSet | Iterable[str] | None) -> SpatialNames:
    """The mapping for a label set (its predefined predicates, i.e. the user's file) or a list
    of predicate names. None, or an empty set, means the default four."""
    if isinstance(labels, LabelSet):
        names = list(labels.predefined_predicates or labels.predicates)
    else:
        names = list(labels or [])
    if not names:
        return DEFAULT_NAMES
    spelling: dict[str, str] = {}
    for name in names:
        canon = geometric_meaning(name)
        if canon is not None:
            spelling.setdefault(canon, name)  # the first spelling in the file wins
    return SpatialNames(spelling)


def centres(boxes: Sequence[Box]) -> np.ndarray:
    arr = np.array([b.rect for b in boxes], dtype=np.float64).reshape(-1, 4)
    return np.stack([(arr[:, 0] + arr[:, 2]) / 2, (arr[:, 1] + arr[:, 3]) / 2], axis=1)


def predicate_matrix(boxes: Sequence[Box]) -> np.ndarray:
    """``out[i, j]`` is the predicate of box i relative to box j ('' on the diagonal / ties)."""
    return point_predicate_matrix(centres(boxes))


# Predicate codes: one byte per ordered pair instead of a Python string reference (8 bytes)
# and the '<U8' temporaries (32 bytes each) a string matrix needs.
NONE, CODE_LEFT, CODE_RIGHT, CODE_ABOVE, CODE_BELOW = range(5)
CODE_NAMES = ("", LEFT, RIGHT, ABOVE, BELOW)
_CODE_NAMES = np.array(CODE_NAMES, dtype=object)
_BLOCK_CELLS = 1 << 20  # pairs per block: the float temporaries stay near 8 MB each


def _codes(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    """The rule on centre offsets (any shape), as int8 codes."""
    horizontal = np.abs(dx) >= np.abs(dy)
    out = np.where(horizontal, np.where(dx < 0, CODE_LEFT, CODE_RIGHT),
                   np.where(dy < 0, CODE_ABOVE, CODE_BELOW)).astype(np.int8)
    out[(dx == 0) & (dy == 0)] = NONE
    return out


def point_predicate_codes(c: np.ndarray) -> np.ndarray:
    """(N, N) int8 codes into CODE_NAMES, computed a block of rows at a time, so memory is one
    byte per ordered pair (10,000 points: 100 MB, where the string matrix asked for GiBs)."""
    c = np.asarray(c, dtype=np.float64).reshape(-1, 2)
    n = len(c)
    out = np.empty((n, n), dtype=np.int8)
    step = max(1, _BLOCK_CELLS // max(1, n))
    for start in range(0, n, step):
        rows = c[start:start + step]
        out[start:start + step] = _codes(rows[:, None, 0] - c[None, :, 0],
                                         rows[:, None, 1] - c[None, :, 1])
    return out


def point_predicate_matrix(c: np.ndarray) -> np.ndarray:
    """The same rule for arbitrary reference points (N, 2), e.g. a robot's end effector, as an
    object array of predicate names."""
    return _CODE_NAMES[point_predicate_codes(c)]


def pair_predicates(c: np.ndarray, subjects: Sequence[int], objects: Sequence[int]) -> list[str]:
    """The predicate of point ``subjects[k]`` relative to ``objects[k]`` for each k: what the
    geometry check needs, in memory linear in the pairs asked for (no N x N matrix)."""
    c = np.asarray(c, dtype=np.float64).reshape(-1, 2)
    if not len(subjects):
        return []
    s, o = np.asarray(subjects, dtype=np.intp), np.asarray(objects, dtype=np.intp)
    return _CODE_NAMES[_codes(c[s, 0] - c[o, 0], c[s, 1] - c[o, 1])].tolist()


def _drop_pairs(keep: np.ndarray, ids: Sequence[int],
                skip: set[tuple[int, int]] | frozenset) -> None:
    """Clear the cells of ``keep`` (rows subjects, columns objects, in ``ids`` order) that
    ``skip`` names: pairs that already have a relation."""
    if not skip:
        return
    pos = {bid: i for i, bid in enumerate(ids)}
    rows = [(pos[s], pos[o]) for s, o in skip if s in pos and o in pos]
    if rows:
        r, c = zip(*rows, strict=True)
        keep[list(r), list(c)] = False


def pairs_from_codes(codes: np.ndarray, ids: Sequence[int], names: SpatialNames,
                     skip: set[tuple[int, int]] | frozenset = frozenset()
                     ) -> list[tuple[int, str, int]]:
    """(subject id, predicate in the set's spelling, object id) for every pair whose layout
    predicate the set has, except the pairs in ``skip``."""
    spelled = np.array([""] + [names.spelling.get(p, "") for p in CODE_NAMES[1:]], dtype=object)
    keep = (spelled != "")[codes]
    _drop_pairs(keep, ids, skip)
    ii, jj = np.nonzero(keep)
    preds = spelled[codes[ii, jj]].tolist()
    return [(ids[i], p, ids[j]) for i, p, j in zip(ii.tolist(), preds, jj.tolist(), strict=True)]


def in_set(mat: np.ndarray, names: SpatialNames) -> np.ndarray:
    """The canonical predicate matrix in the set's spelling ('' where the set lacks it)."""
    if names is DEFAULT_NAMES or names.spelling == DEFAULT_NAMES.spelling:
        return mat
    out = np.full(mat.shape, "", dtype=object)
    for canon, spelled in names.spelling.items():
        out[mat == canon] = spelled
    return out


def predicate_between(a: Box, b: Box) -> str | None:
    return predicate_matrix([a, b])[0, 1] or None


def pairs_from_matrix(mat: np.ndarray, ids: Sequence[int],
                      skip: set[tuple[int, int]] | frozenset = frozenset()
                      ) -> list[tuple[int, str, int]]:
    """(subject id, predicate, object id) for every non-empty cell not in ``skip``."""
    keep = mat != ""
    _drop_pairs(keep, ids, skip)
    ii, jj = np.nonzero(keep)
    preds = mat[ii, jj].tolist()
    return [(ids[i], p, ids[j]) for i, p, j in zip(ii.tolist(), preds, jj.tolist(), strict=True)]


def _pairs(boxes: Sequence[Box], skip: set[tuple[int, int]] | frozenset = frozenset(),
           names: SpatialNames = DEFAULT_NAMES) -> list[tuple[int, str, int]]:
    """Vectorised: 300 boxes are 89,700 ordered pairs, too many for a Python double loop."""
    if len(boxes) < 2 or not names.spelling:
        return []
    return pairs_from_codes(point_predicate_codes(centres(boxes)), [b.id for b in boxes], names,
                            skip)


def all_pair_relations(boxes: Sequence[Box], labels: LabelSet | None = None
                       ) -> list[tuple[int, str, int]]:
    """(subject id, predicate, object id) for every ordered pair that has a geometric predicate
    in the set (default: the four)."""
    return _pairs(boxes, names=spatial_names(labels))


def suggest_missing(ann: ImageAnnotation, labels: LabelSet | None = None
                    ) -> list[tuple[int, str, int]]:
    """A geometric predicate, spelled as in ``labels``' predicate set, for every ordered pair of
    boxes that has no relation yet (see :class:`SpatialNames` for what a custom set gets)."""
    return _pairs(list(ann.boxes.values()), ann.related_pairs(), spatial_names(labels))


def suggestion_note(labels: LabelSet | None) -> str | None:
    """Why G / ``suggest`` offer fewer suggestions with this predicate set (None: no limit)."""
    return spatial_names(labels).note()
