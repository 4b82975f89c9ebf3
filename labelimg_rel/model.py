"""Annotation model: boxes, relations and one image's annotation. Pure Python, no Qt.

The model is the single source of truth. Relations reference box *ids* (never labels), and every
mutating method keeps the annotation valid, so the GUI, the CLI and the format readers can all rely
on it: a relation never points at a missing box, never at its own subject, and never repeats.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

from .errors import ModelError


@dataclass
class Box:
    id: int
    label: str
    xmin: int
    ymin: int
    xmax: int
    ymax: int
    difficult: bool = False
    truncated: bool = False
    pose: str = "Unspecified"
    # Serialized XML of child elements we do not interpret, written back on save.
    extra_xml: list[str] = field(default_factory=list)

    @property
    def rect(self) -> tuple[int, int, int, int]:
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    @property
    def width(self) -> int:
        return self.xmax - self.xmin

    @property
    def height(self) -> int:
        return self.ymax - self.ymin

    @property
    def center(self) -> tuple[float, float]:
        return ((self.xmin + self.xmax) / 2.0, (self.ymin + self.ymax) / 2.0)


@dataclass
class Relation:
    id: int
    subject_id: int
    predicate: str
    object_id: int
    # Set when the relation needs a human look, e.g. "ambiguous: 2 boxes labelled 'cup'".
    flag: str | None = None

    @property
    def key(self) -> tuple[int, str, int]:
        return (self.subject_id, self.predicate, self.object_id)


@dataclass
class UnresolvedRelation:
    """A relation from a label-based file that names no usable box; kept so nothing is lost."""

    subject_label: str
    predicate: str
    object_label: str
    reason: str


@dataclass
class RobotPosition:
    x: float
    y: float
    z: float
    frame: str | None = None
    stamp_ns: int | None = None
    dt_ms: float | None = None


def _finite_int(value: float, what: str) -> int:
    if not math.isfinite(value):
        raise ModelError(f"{what} is not a finite number")
    return int(round(value))


def normalize_rect(
    rect: tuple[float, float, float, float], width: int, height: int
) -> tuple[int, int, int, int]:
    """Order the corners, round to integer pixels and clamp to the image (VOC convention)."""
    x1, y1, x2, y2 = (_finite_int(v, "box coordinate") for v in rect)
    x1, x2 = sorted((x1, x2))
    y1, y2 = sorted((y1, y2))
    if width > 0:
        x1, x2 = max(0, min(x1, width)), max(0, min(x2, width))
    if height > 0:
        y1, y2 = max(0, min(y1, height)), max(0, min(y2, height))
    return (x1, y1, x2, y2)


@dataclass
class ImageAnnotation:
    filename: str
    width: int
    height: int
    depth: int = 3
    folder: str = ""
    path: str = ""
    verified: bool = False
    boxes: dict[int, Box] = field(default_factory=dict)
    relations: dict[int, Relation] = field(default_factory=dict)
    unresolved: list[UnresolvedRelation] = field(default_factory=list)
    robot_position: RobotPosition | None = None
    segmented: str = "0"
    # Serialized XML of top-level elements we do not interpret, written back on save.
    extra_xml: list[str] = field(default_factory=list)

    # ---- ids -------------------------------------------------------------------------------
    def next_box_id(self) -> int:
        return max(self.boxes, default=0) + 1

    def next_relation_id(self) -> int:
        return max(self.relations, default=0) + 1

    # ---- boxes -----------------------------------------------------------------------------
    def add_box(
        self,
        label: str,
        rect: tuple[float, float, float, float],
        box_id: int | None = None,
        difficult: bool = False,
    ) -> Box:
        if box_id is None:
            box_id = self.next_box_id()
        if box_id in self.boxes:
            raise ModelError(f"box id {box_id} already exists")
        if box_id <= 0:
            raise ModelError(f"box id {box_id} must be a positive integer")
        x1, y1, x2, y2 = normalize_rect(rect, self.width, self.height)
        box = Box(box_id, label, x1, y1, x2, y2, difficult=difficult)
        self.boxes[box_id] = box
        return box

    def insert_box(self, box: Box) -> None:
        """Put back a box object (undo of a delete) with its original id."""
        if box.id in self.boxes:
            raise ModelError(f"box id {box.id} already exists")
        self.boxes[box.id] = box

    def set_box_rect(self, box_id: int, rect: tuple[float, float, float, float]) -> Box:
        box = self.box(box_id)
        box.xmin, box.ymin, box.xmax, box.ymax = normalize_rect(rect, self.width, self.height)
        return box

    def set_box_label(self, box_id: int, label: str) -> Box:
        box = self.box(box_id)
        box.label = label
        return box

    def box(self, box_id: int) -> Box:
        try:
            return self.boxes[box_id]
        except KeyError:
            raise ModelError(f"no box with id {box_id}") from None

    def relations_of(self, box_id: int) -> list[Relation]:
        return [r for r in self.relations.values() if box_id in (r.subject_id, r.object_id)]

    def remove_box(self, box_id: int) -> tuple[Box, list[Relation]]:
        """Remove a box and every relation touching it; returns both so undo can restore them."""
        box = self.box(box_id)
        gone = self.relations_of(box_id)
        for rel in gone:
            del self.relations[rel.id]
        del self.boxes[box_id]
        return box, gone

    # ---- relations -------------------------------------------------------------------------
    def find_relation(self, subject_id: int, predicate: str, object_id: int) -> Relation | None:
        for rel in self.relations.values():
            if (rel.subject_id == subject_id and rel.object_id == object_id
                    and rel.predicate == predicate):
                return rel
        return None

    def check_relation(
        self, subject_id: int, predicate: str, object_id: int, ignore_id: int | None = None
    ) -> None:
        for bid in (subject_id, object_id):
            if bid not in self.boxes:
                raise ModelError(f"relation refers to missing box id {bid}", "missing_box")
        if subject_id == object_id:
            raise ModelError(f"box {subject_id} cannot be related to itself", "self_relation")
        if not predicate.strip():
            raise ModelError("predicate is empty")
        dup = self.find_relation(subject_id, predicate, object_id)
        if dup is not None and dup.id != ignore_id:
            raise ModelError(
                f"relation #{dup.id} already says {subject_id} {predicate!r} {object_id}",
                "duplicate")

    def add_relation(
        self,
        subject_id: int,
        predicate: str,
        object_id: int,
        relation_id: int | None = None,
        flag: str | None = None,
    ) -> Relation:
        self.check_relation(subject_id, predicate, object_id)
        if relation_id is None:
            relation_id = self.next_relation_id()
        if relation_id in self.relations:
            raise ModelError(f"relation id {relation_id} already exists")
        rel = Relation(relation_id, subject_id, predicate, object_id, flag)
        self.relations[relation_id] = rel
        return rel

    def insert_relation(self, rel: Relation) -> None:
        """Put back a relation object (undo of a delete) with its original id."""
        self.check_relation(rel.subject_id, rel.predicate, rel.object_id)
        if rel.id in self.relations:
            raise ModelError(f"relation id {rel.id} already exists")
        self.relations[rel.id] = rel

    def relation(self, relation_id: int) -> Relation:
        try:
            return self.relations[relation_id]
        except KeyError:
            raise ModelError(f"no relation with id {relation_id}") from None

    def remove_relation(self, relation_id: int) -> Relation:
        return self.relations.pop(self.relation(relation_id).id)

    def set_predicate(self, relation_id: int, predicate: str) -> Relation:
        rel = self.relation(relation_id)
        self.check_relation(rel.subject_id, predicate, rel.object_id, ignore_id=rel.id)
        rel.predicate = predicate
        return rel

    def reverse_relation(self, relation_id: int) -> Relation:
        rel = self.relation(relation_id)
        self.check_relation(rel.object_id, rel.predicate, rel.subject_id, ignore_id=rel.id)
        rel.subject_id, rel.object_id = rel.object_id, rel.subject_id
        return rel

    # ---- misc ------------------------------------------------------------------------------
    def sort_by_id(self) -> None:
        """Restore id order after an undo re-inserted items, so saved files stay in order."""
        self.boxes = dict(sorted(self.boxes.items()))
        self.relations = dict(sorted(self.relations.items()))

    def copy(self) -> ImageAnnotation:
        return copy.deepcopy(self)

    def is_empty(self) -> bool:
        return not self.boxes and not self.relations and not self.unresolved


def read_label_file(path: str) -> list[str]:
    """One label per line; blank lines and ``#`` comments skipped, order kept, repeats dropped."""
    out: list[str] = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            text = line.strip()
            if text and not text.startswith("#") and text not in out:
                out.append(text)
    return out


def read_inverse_file(path: str) -> dict[str, str]:
    """``a | b`` lines -> {a: b, b: a}. See data/predicate_inverses.txt for the syntax."""
    out: dict[str, str] = {}
    with open(path, encoding="utf-8") as fh:
        for line_no, line in enumerate(fh, 1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            parts = [p.strip() for p in text.split("|")]
            if len(parts) != 2 or not all(parts):
                raise ValueError(f"{path}:{line_no}: expected 'predicate | inverse', got {text!r}")
            out[parts[0]], out[parts[1]] = parts[1], parts[0]
    return out


@dataclass
class LabelSet:
    """The known classes and predicates; unknown ones met in files are appended, never dropped."""

    classes: list[str] = field(default_factory=list)
    predicates: list[str] = field(default_factory=list)
    inverses: dict[str, str] = field(default_factory=dict)
    # Label lists as given by the user's files, before anything met in annotations was added.
    predefined_classes: list[str] = field(default_factory=list)
    predefined_predicates: list[str] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.predefined_classes = self.predefined_classes or list(self.classes)
        self.predefined_predicates = self.predefined_predicates or list(self.predicates)

    def add_class(self, label: str) -> bool:
        if label in self.classes:
            return False
        self.classes.append(label)
        return True

    def add_predicate(self, predicate: str) -> bool:
        if predicate in self.predicates:
            return False
        self.predicates.append(predicate)
        return True

    def absorb(self, ann: ImageAnnotation) -> None:
        for box in ann.boxes.values():
            self.add_class(box.label)
        for rel in ann.relations.values():
            self.add_predicate(rel.predicate)
