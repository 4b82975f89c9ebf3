"""Geometric predicates: the vectorised matrix agrees with a plain loop; ties are documented."""

import numpy as np

from labelimg_rel.model import Box, ImageAnnotation
from labelimg_rel.spatial import predicate_between, predicate_matrix, suggest_missing


def loop_predicate(a: Box, b: Box) -> str:
    (ax, ay), (bx, by) = a.center, b.center
    dx, dy = ax - bx, ay - by
    if dx == 0 and dy == 0:
        return ""
    if abs(dx) >= abs(dy):
        return "left of" if dx < 0 else "right of"
    return "above" if dy < 0 else "below"


def test_vectorised_matches_loop_on_random_boxes():
    rng = np.random.default_rng(3)
    for _ in range(20):
        boxes = []
        for i in range(int(rng.integers(2, 12))):
            x, y = (int(v) for v in rng.integers(0, 500, 2))
            w, h = (int(v) for v in rng.integers(1, 200, 2))
            boxes.append(Box(i + 1, "b", x, y, x + w, y + h))
        mat = predicate_matrix(boxes)
        for i, a in enumerate(boxes):
            for j, b in enumerate(boxes):
                assert mat[i, j] == ("" if i == j else loop_predicate(a, b))


def test_ties_and_identical_centres():
    a = Box(1, "a", 0, 0, 10, 10)
    diagonal = Box(2, "b", 20, 20, 30, 30)
    assert predicate_between(a, diagonal) == "left of"  # exact diagonal: horizontal wins
    inside = Box(3, "c", 2, 2, 8, 8)
    assert predicate_between(a, inside) is None  # same centre: no predicate


def test_suggest_only_fills_pairs_without_any_relation():
    ann = ImageAnnotation(filename="x", width=100, height=100)
    for x in (0, 40, 80):
        ann.add_box("b", (x, 40, x + 10, 50))
    ann.add_relation(1, "above", 2)  # wrong, but the user's: left alone
    suggested = suggest_missing(ann)
    assert (1, "left of", 2) not in suggested
    assert len(suggested) == 5 and (2, "right of", 1) in suggested
