"""Consistency review: every way an image's labels can be wrong that a machine can see.

Kinds: ``contradiction`` (A left of B and A right of B), ``inverse_conflict`` (A left of B and
B left of A: the relation disagrees with its inverse), ``self_relation``, ``duplicate``,
``missing_box`` (a relation naming a box that does not exist), ``unknown_label``,
``unknown_predicate``, ``box_outside``; from label-based reference files ``resolved`` (a repeated
label placed by the box layout: likely right, worth a look), ``ambiguous`` (placed by the
last-box rule or among several pairs that fit equally) and ``unresolved``; ``pose_mismatch``
(the robot's box does not hold its projected end effector), ``carried_box`` (a box
``propagate`` could not match); ``geometry`` (optional: the predicate disagrees with the boxes'
layout, judged with the predicate set's own names, see
:class:`labelimg_rel.spatial.SpatialNames`) and ``unreadable`` (the file itself). Pure Python,
shared by the GUI dock and ``labelimg-rel check``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from .effector import DEFAULT_ROBOT_LABEL, reference_points
from .label_resolution import is_resolved_flag
from .model import ImageAnnotation, LabelSet
from .spatial import SpatialNames, pair_predicates, spatial_names


@dataclass
class Issue:
    kind: str
    message: str
    relation_ids: list[int] = field(default_factory=list)
    box_ids: list[int] = field(default_factory=list)

    def to_json(self) -> dict[str, object]:
        return {"kind": self.kind, "message": self.message, "relation_ids": self.relation_ids,
                "box_ids": self.box_ids}


def _axis(predicate: str, inverses: dict[str, str]) -> frozenset[str] | None:
    inv = inverses.get(predicate)
    return frozenset((predicate, inv)) if inv is not None else None


def review(ann: ImageAnnotation, labels: LabelSet,
           problems: list[tuple[str, str]] | tuple[()] = (), geometry: bool = False,
           effector: tuple[float, float] | None = None,
           robot_label: str = DEFAULT_ROBOT_LABEL) -> list[Issue]:
    """Issues of one image. ``problems`` are the faults lenient parsing recorded for its file;
    ``effector`` (the robot's synced pose through the camera) adds ``pose_mismatch`` and puts
    the robot at its end effector for the geometry check."""
    issues = [Issue(kind, message) for kind, message in problems]
    inv = labels.inverses
    boxes = ann.boxes

    def name(bid: int) -> str:
        return f"{boxes[bid].label} #{bid}"

    rels = list(ann.relations.values())
    by_pair: dict[tuple[int, int], list] = {}
    for rel in rels:
        by_pair.setdefault((rel.subject_id, rel.object_id), []).append(rel)
    for (s, o), group in by_pair.items():
        for i, a in enumerate(group):
            for b in group[i + 1:]:
                if inv.get(a.predicate) == b.predicate and a.predicate != b.predicate:
                    issues.append(Issue("contradiction",
                                        f"{name(s)} is both '{a.predicate}' and '{b.predicate}' "
                                        f"{name(o)}", [a.id, b.id], [s, o]))
        if s < o:  # each unordered pair once
            for a in group:
                axis = _axis(a.predicate, inv)
                for b in by_pair.get((o, s), []):
                    if axis and b.predicate in axis and b.predicate != inv[a.predicate]:
                        issues.append(Issue(
                            "inverse_conflict",
                            f"{name(s)} '{a.predicate}' {name(o)} but {name(o)} '{b.predicate}' "
                            f"{name(s)} (expected '{inv[a.predicate]}')", [a.id, b.id], [s, o]))
    known_classes = set(labels.predefined_classes)
    known_preds = set(labels.predefined_predicates)
    for box in boxes.values():
        if known_classes and box.label not in known_classes:
            issues.append(Issue("unknown_label", f"{name(box.id)}: label '{box.label}' is not "
                                "in the predefined classes", box_ids=[box.id]))
        if box.xmin < 0 or box.ymin < 0 or box.xmax > ann.width or box.ymax > ann.height:
            issues.append(Issue("box_outside", f"{name(box.id)} lies outside the image",
                                box_ids=[box.id]))
    for rel in rels:
        if known_preds and rel.predicate not in known_preds:
            issues.append(Issue("unknown_predicate", f"relation #{rel.id}: predicate "
                                f"'{rel.predicate}' is not predefined", [rel.id]))
        if rel.flag:
            issues.append(Issue("resolved" if is_resolved_flag(rel.flag) else "ambiguous",
                                f"relation #{rel.id}: {rel.flag}", [rel.id],
                                [rel.subject_id, rel.object_id]))
    for un in ann.unresolved:
        issues.append(Issue("unresolved", f"<{un.subject_label}, {un.predicate}, "
                                          f"{un.object_label}>: {un.reason}"))
    if geometry and rels:
        issues.extend(_geometry(ann, spatial_names(labels), effector, robot_label))
    if effector is not None:
        issues.extend(_pose_mismatch(ann, effector, robot_label))
    issues.extend(_carried(ann))
    return issues


def _pose_mismatch(ann: ImageAnnotation, effector: tuple[float, float],
                   robot_label: str) -> list[Issue]:
    """The robot's box must hold its projected end effector: if not, the pose, the clock
    offset, the camera or the box is wrong."""
    robots = [b for b in ann.boxes.values() if b.label == robot_label]
    u, v = effector
    if not robots or any(b.xmin <= u <= b.xmax and b.ymin <= v <= b.ymax for b in robots):
        return []
    return [Issue("pose_mismatch", f"the projected end effector ({u:.0f}, {v:.0f}) is outside "
                                   f"the {robot_label} box #{robots[0].id}: check the box, the "
                                   "pose sync or the camera", box_ids=[b.id for b in robots])]


_CARRIED = re.compile(r'<propagated_from\b[^>]*\bflagged_boxes="([\d,]+)"')


def _carried(ann: ImageAnnotation) -> list[Issue]:
    """Boxes that `propagate` carried but could not match in this frame, until verified."""
    if ann.verified:
        return []
    out = []
    for xml in ann.extra_xml:
        m = _CARRIED.search(xml)
        if m:
            ids = [int(x) for x in m.group(1).split(",") if x and int(x) in ann.boxes]
            if ids:
                out.append(Issue("carried_box", f"box(es) {', '.join(f'#{i}' for i in ids)} "
                                                "matched poorly when carried from an earlier "
                                                "frame: check where they are", box_ids=ids))
    return out


def _geometry(ann: ImageAnnotation, names: SpatialNames,
              effector: tuple[float, float] | None = None,
              robot_label: str = DEFAULT_ROBOT_LABEL) -> list[Issue]:
    """Predicates of the set that mean left of/right of/above/below, compared with the layout
    (the same mapping the suggester uses; the robot at its end effector when known); the
    expected one is named in the set's spelling."""
    index = {bid: i for i, bid in enumerate(ann.boxes)}
    spatial = [(rel, meaning) for rel in ann.relations.values()
               if (meaning := names.meaning(rel.predicate)) is not None]
    layout = pair_predicates(reference_points(ann, robot_label, effector),
                             [index[rel.subject_id] for rel, _m in spatial],
                             [index[rel.object_id] for rel, _m in spatial])
    out = []
    for (rel, meaning), expected in zip(spatial, layout, strict=True):
        if expected and expected != meaning:
            shown = names.spelling.get(expected, expected)
            out.append(Issue("geometry", f"relation #{rel.id} says '{rel.predicate}' but the "
                             f"boxes look '{shown}'", [rel.id],
                             [rel.subject_id, rel.object_id]))
    return out


@dataclass
class FlagCounts:
    """Relations from label-based files: placed by geometry, still ambiguous, not placed."""

    resolved: int = 0
    ambiguous: int = 0
    unresolved: int = 0

    def add(self, ann: ImageAnnotation) -> FlagCounts:
        for rel in ann.relations.values():
            if rel.flag:
                if is_resolved_flag(rel.flag):
                    self.resolved += 1
                else:
                    self.ambiguous += 1
        self.unresolved += len(ann.unresolved)
        return self

    @property
    def total(self) -> int:
        return self.resolved + self.ambiguous + self.unresolved

    def summary(self) -> str:
        return (f"{self.resolved} resolved by geometry, {self.ambiguous} still ambiguous, "
                f"{self.unresolved} unresolved")


def flag_counts(anns: Iterable[ImageAnnotation]) -> FlagCounts:
    out = FlagCounts()
    for ann in anns:
        out.add(ann)
    return out


def flag_message(ann: ImageAnnotation) -> str | None:
    """The window's line when an image with flagged relations opens (None: nothing flagged)."""
    counts = flag_counts([ann])
    if not counts.total:
        return None
    return f"Relations from label-based file: {counts.summary()}; review them in the Issues dock"


def label_set_notes(labels: LabelSet) -> list[str]:
    """What the user's predicate and inverse files mean for suggestions and the checks."""
    out = []
    note = spatial_names(labels).note()
    if note is not None:
        out.append(note)
    known = set(labels.predefined_predicates)
    if known:
        strangers = sorted(p for p in labels.inverses if p not in known)
        if strangers:
            out.append("the inverse pairs name predicate(s) not in the predicate set: "
                       + ", ".join(repr(p) for p in strangers))
        spatial = spatial_names(labels).spelling.values()
        if any(p not in labels.inverses for p in spatial):
            lacking = [p for p in spatial if p not in labels.inverses]
            out.append(f"no inverse given for {', '.join(repr(p) for p in lacking)}: "
                       "contradictions with them are not found (give --inverses FILE)")
    return out
