"""Which boxes a label-based relation means: the reference format names relation ends by label.

Labels are resolved to box ids deterministically. When a label names several boxes, a relation
with a spatial predicate goes to the box pair whose layout agrees with it (see ``_plan_group``),
any other to the last such box (as the reference tool's canvas did); either way the relation
carries a flag: ``resolved by geometry: ...`` when every best-agreeing assignment puts it on that
pair, ``ambiguous: ...`` (with how many candidates the geometry fits) otherwise. A relation that
still cannot be placed is kept as unresolved, never dropped. Core logic, no file format here:
``formats/reference.py`` reads the file and calls ``resolve_relations``.
"""

from __future__ import annotations

import bisect
import itertools
from collections import Counter
from collections.abc import Iterator
from typing import Any

from .model import MAX_ID, ImageAnnotation, UnresolvedRelation
from .spatial import DEFAULT_INVERSES, centres, geometric_meaning, pair_predicates

RESOLVED_PREFIX = "resolved by geometry"
SEARCH_STEPS = 60_000  # candidate evaluations per frame; beyond: the best found so far
SEARCH_CELLS = 200_000  # triples x candidate pairs per label pair beyond which: the last-box rule
SEARCH_DEPTH = 400  # relations per label pair beyond which: the last-box rule (recursion depth)

class _Triple:
    """One relation of the file: labels, predicate, and the box pairs it may name."""

    __slots__ = ("index", "item", "subj", "obj", "pred", "canon", "subjects", "objects",
                 "n_cands", "cands", "agree")

    def __init__(self, index: int, item: dict[str, Any], by_label: dict[str, list[int]]) -> None:
        self.index, self.item = index, item
        self.subj = item.get("subject_label", "").strip()
        self.obj = item.get("object_label", "").strip()
        self.pred = item.get("predicate", "").strip()
        self.canon = geometric_meaning(self.pred) if self.pred else None
        self.subjects = by_label.get(self.subj, [])
        self.objects = by_label.get(self.obj, [])
        self.n_cands = len(self.subjects) * len(self.objects) - (
            len(self.subjects) if self.subj == self.obj else 0)
        self.cands: list[tuple[int, int]] = []  # filled for the relations that are planned
        self.agree: list[bool] = []

    @property
    def identity(self) -> tuple[str, str, str]:
        return (self.subj, self.pred, self.obj)

    def candidates(self) -> Iterator[tuple[int, int]]:
        """Every (subject, object) box pair, the reference canvas's preference first: the last
        subject box, then the last object box; self pairs left out."""
        return ((s, o) for s in reversed(self.subjects) for o in reversed(self.objects)
                if s != o)


# triple index -> (subject id, object id, flag), or the reason it cannot be placed
Plan = dict[int, "tuple[int, int, str] | str"]
NO_PAIR_LEFT = "no distinct box pair left for these labels (self or duplicate relation)"


def resolve_relations(ann: ImageAnnotation, preds: list[dict[str, Any]], geometry: bool = True
                      ) -> None:
    """Add the file's relations in file order; repeated labels are planned per label pair."""
    by_label: dict[str, list[int]] = {}
    for box in ann.boxes.values():
        by_label.setdefault(box.label, []).append(box.id)
    triples = [_Triple(i, item, by_label) for i, item in enumerate(preds)]
    plan: Plan = {}
    if geometry:
        groups: dict[frozenset[str], list[_Triple]] = {}
        for t in triples:
            if t.canon is not None and t.n_cands > 1:
                groups.setdefault(frozenset((t.subj, t.obj)), []).append(t)
        points: Any = None
        pos: dict[int, int] = {}
        budget = [SEARCH_STEPS]
        for group in groups.values():
            if len(group) > SEARCH_DEPTH or sum(t.n_cands for t in group) > SEARCH_CELLS:
                continue
            if points is None:  # only the candidate pairs: no N x N matrix (10k boxes: 800 MB)
                pos = {bid: i for i, bid in enumerate(ann.boxes)}
                points = centres(list(ann.boxes.values()))
            for t in group:
                t.cands = list(t.candidates())
                meant = pair_predicates(points, [pos[s] for s, _ in t.cands],
                                        [pos[o] for _, o in t.cands])
                t.agree = [m == t.canon for m in meant]
            plan.update(_plan_group(group, by_label, budget))
    cursor: dict[tuple[str, str, str], int] = {}  # identical relations skip taken pairs
    for t in triples:
        planned = plan.get(t.index)
        if isinstance(planned, str):
            ann.unresolved.append(UnresolvedRelation(t.subj, t.pred, t.obj, planned))
        elif planned is not None:
            s, o, flag = planned
            ann.add_relation(s, t.pred, o, relation_id=_relation_id(t.item.get("ID"), ann),
                             flag=flag)
        else:
            _last_box_rule(ann, t, by_label, geometry, cursor)


def _counts(t: _Triple, by_label: dict[str, list[int]]) -> str:
    return ", ".join(f"{len(by_label[lab])} boxes labelled {lab!r}"
                     for lab in dict.fromkeys((t.subj, t.obj)) if len(by_label[lab]) > 1)


def _last_box_rule(ann: ImageAnnotation, t: _Triple, by_label: dict[str, list[int]],
                   geometry: bool, cursor: dict[tuple[str, str, str], int]) -> None:
    """The reference canvas's rule: the last box of each label; then, in reverse document
    order, the first pair that makes a valid, new relation. Only an identical relation of the
    file can have taken a pair, so each identical one resumes where the previous stopped."""
    def unresolved(reason: str) -> None:
        ann.unresolved.append(UnresolvedRelation(t.subj, t.pred, t.obj, reason))

    if not t.pred:
        return unresolved("no predicate")
    missing = [lab for lab in dict.fromkeys((t.subj, t.obj)) if not by_label.get(lab)]
    if missing:
        return unresolved("no box labelled " + " or ".join(repr(m) for m in missing))
    start = cursor.get(t.identity, 0)
    for k, (s, o) in enumerate(itertools.islice(t.candidates(), start, None), start):
        if ann.find_relation(s, t.pred, o) is None:
            cursor[t.identity] = k + 1
            flag = None
            if t.n_cands > 1 or len(t.subjects) > 1 or len(t.objects) > 1:
                why = ("" if not geometry else "; no geometric meaning" if t.canon is None
                       else "; too many candidates to compare the layout")
                flag = f"ambiguous: {_counts(t, by_label)}{why}; resolved to #{s} -> #{o}"
            ann.add_relation(s, t.pred, o, relation_id=_relation_id(t.item.get("ID"), ann),
                             flag=flag)
            return None
    cursor[t.identity] = t.n_cands
    return unresolved(NO_PAIR_LEFT)


def _plan_group(group: list[_Triple], by_label: dict[str, list[int]], budget: list[int]
                ) -> Plan:
    """Box pairs for the spatial relations of one label pair, chosen together.

    Exhaustive depth-first search over the assignments (each relation to one of its candidate
    pairs, or unplaced), minimising lexicographically: relations left unplaced, contradictions
    created (A p B with A inverse(p) B, or with B p A), relations whose predicate disagrees with
    the layout, and pairs used twice; ties go to the reference tool's last-box preference in file
    order. A duplicate <s, p, o> is never made, and identical relations of the file take their
    pairs in increasing candidate order (they are interchangeable: this keeps the search from
    trying each permutation). The best first descent is the greedy choice, so when the frame's
    step budget runs out the best assignment found so far is used. A relation is ``resolved``
    when it agrees with the layout and every best assignment contains it (known from a complete
    search, or when r identical relations have exactly r agreeing pairs and the best
    assignment disagrees nowhere); otherwise ``ambiguous``. Unplaced only when no assignment
    places them all.
    """
    first: dict[tuple[str, str, str], int] = {}
    for t in group:
        first.setdefault(t.identity, t.index)
    order = sorted(group, key=lambda t: (sum(t.agree) or t.n_cands + 1, first[t.identity],
                                         t.index))
    twin = [k > 0 and order[k - 1].identity == t.identity for k, t in enumerate(order)]
    # Disagreements the remaining relations cannot avoid: a run of r identical relations takes
    # r distinct pairs in increasing order, so at most as many agree as agreeing pairs are left.
    fits = [[c for c, ok in enumerate(t.agree) if ok] for t in order]
    run_left = [1] * len(order)  # relations from k to the end of its run
    for k in range(len(order) - 2, -1, -1):
        if twin[k + 1]:
            run_left[k] = run_left[k + 1] + 1
    floor = [0] * (len(order) + 1)  # from the start of the next run on
    for k in range(len(order) - 1, -1, -1):
        floor[k] = floor[k + 1] + (max(0, run_left[k] - len(fits[k])) if not twin[k] else 0)
    next_run = [0] * len(order)
    for k in range(len(order) - 1, -1, -1):
        next_run[k] = k + 1 if k + 1 == len(order) or not twin[k + 1] else next_run[k + 1]
    raw: dict[tuple[int, int], set[str]] = {}
    canon: dict[tuple[int, int], dict[str, int]] = {}
    choice: list[int] = [-1] * len(order)  # candidate index, -1 unplaced
    best: list[Any] = [None, None, None, set()]  # cost, rank key, choice, in every best
    cut = [False]  # the budget stopped the search: "every best assignment" is unknown
    by_file = sorted(range(len(order)), key=lambda k: order[k].index)

    def step(t: _Triple, c: int) -> tuple[int, int, int, int] | None:
        pair = t.cands[c]
        if t.pred in raw.get(pair, ()):
            return None
        meaning = t.canon or ""  # the search only places spatial triples
        here, back = canon.get(pair, {}), canon.get((pair[1], pair[0]), {})
        contra = here.get(DEFAULT_INVERSES[meaning], 0) + back.get(meaning, 0)
        return (0, contra, 0 if t.agree[c] else 1, 1 if pair in raw else 0)

    def place(t: _Triple, c: int, sign: int) -> None:
        pair = t.cands[c]
        meaning = t.canon or ""
        counts = canon.setdefault(pair, {})
        counts[meaning] = counts.get(meaning, 0) + sign
        if sign > 0:
            raw.setdefault(pair, set()).add(t.pred)
            return
        raw[pair].discard(t.pred)
        if not raw[pair]:
            del raw[pair]
        if not counts[meaning]:
            del counts[meaning]
            if not counts:
                del canon[pair]

    def leaf(cost: tuple[int, ...]) -> None:
        budget[0] -= len(order)
        rank = tuple(choice[k] if choice[k] >= 0 else order[k].n_cands for k in by_file)
        if best[0] is None or cost < best[0]:
            best[:] = [cost, rank, list(choice), {
                (order[k].cands[c], order[k].pred) for k, c in enumerate(choice) if c >= 0}]
        elif cost == best[0]:
            if best[3]:
                best[3] &= {(order[k].cands[c], order[k].pred)
                            for k, c in enumerate(choice) if c >= 0}
            if rank < best[1]:
                best[1], best[2] = rank, list(choice)

    def search(k: int, cost: tuple[int, int, int, int]) -> None:
        if k == len(order):
            return leaf(cost)
        t = order[k]
        after = choice[k - 1] if twin[k] else -1
        if best[0] is not None:
            if budget[0] <= 0:
                cut[0] = True
                return None
            unavoidable = max(0, run_left[k] - (len(fits[k]) - bisect.bisect_right(fits[k], after)))
            if (cost[0], cost[1], cost[2] + unavoidable + floor[next_run[k]], cost[3]) > best[0]:
                return None
        if twin[k] and after < 0:  # the identical relation before is unplaced: so is this one
            options = []
        else:
            options = [(inc, c) for c in range(after + 1, len(t.cands))
                       if (inc := step(t, c)) is not None]
            budget[0] -= len(t.cands) - after
            options.sort()
        options.append(((1, 0, 0, 0), -1))
        for inc, c in options:
            choice[k] = c
            if c >= 0:
                place(t, c, 1)
            search(k + 1, (cost[0] + inc[0], cost[1] + inc[1], cost[2] + inc[2],
                           cost[3] + inc[3]))
            if c >= 0:
                place(t, c, -1)
        choice[k] = -1
        return None

    search(0, (0, 0, 0, 0))
    common = best[3] if not cut[0] else set()
    # Without the whole search: a class of r identical relations with exactly r agreeing pairs
    # is forced when the best assignment has no disagreement (then no best one has any).
    size = Counter(t.identity for t in order)
    forced = best[0][:3] == (0, 0, 0)
    plan: Plan = {}
    for k, t in enumerate(order):
        c = best[2][k]
        if c < 0:
            plan[t.index] = NO_PAIR_LEFT
            continue
        s, o = t.cands[c]
        confidence = f"geometry agrees with {len(fits[k])} of {t.n_cands} candidates"
        sure = t.agree[c] and ((t.cands[c], t.pred) in common
                               or forced and size[t.identity] == len(fits[k]))
        plan[t.index] = (s, o, f"{RESOLVED_PREFIX}: {_counts(t, by_label)}; {confidence}"
                         if sure else
                         f"ambiguous: {_counts(t, by_label)}; {confidence}; resolved to "
                         f"#{s} -> #{o}")
    return plan


def _relation_id(raw: Any, ann: ImageAnnotation) -> int | None:
    """The file's ID when usable; otherwise (text, out of 1..MAX_ID, taken) a new one."""
    if isinstance(raw, bool) or not isinstance(raw, (int, str)) or len(str(raw)) > 12:
        return None
    try:
        rid = int(raw)
    except ValueError:
        return None
    return rid if 0 < rid <= MAX_ID and rid not in ann.relations else None


def is_resolved_flag(flag: str | None) -> bool:
    """A flag the geometric resolution set on a relation it is sure of."""
    return flag is not None and flag.startswith(RESOLVED_PREFIX)
