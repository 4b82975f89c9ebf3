"""Annotation model: boxes, relations and one image's annotation. Pure Python, no Qt.

The model is the single source of truth. Relations reference box *ids* (never labels), and every
mutating method keeps the annotation valid, so the GUI, the CLI and the format readers can all rely
on it: a relation never points at a missing box, never at its own subject, and never repeats.

Relations are indexed by (subject, object) and by box, so lookups stay O(1) on a fully related
300-box frame (89,700 relations); without it filling such a frame took minutes.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field

from .errors import ModelError

# Ids travel through Qt signals and widgets as C ints: larger ones would abort the window.
MAX_ID = 2**31 - 1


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
    # A reference file's centre coordinates as read (x, y, width, height: fractions kept) and
    # the whole-pixel rect they gave: written back as read while the box keeps that rect.
    read_centre: tuple[float, float, float, float] | None = field(
        default=None, compare=False, repr=False)
    read_rect: tuple[int, int, int, int] | None = field(default=None, compare=False, repr=False)

    @property
    def rect(self) -> tuple[int, int, int, int]:
        return (self.xmin, self.ymin, self.xmax, self.ymax)

    def exact_centre(self) -> tuple[float, float, float, float] | None:
        """The coordinates as read from a reference file, while the box is unchanged."""
        return self.read_centre if self.read_rect == self.rect else None

    def rounded_from_file(self) -> bool:
        """True when the file gave fractional coordinates that this box holds rounded."""
        return self.read_centre is not None and any(v != int(v) for v in self.read_centre)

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
    # Relation index: (subject, object) -> {predicate: relation id}, box id -> relation ids.
    # Rebuilt when ``relations`` was replaced or resized behind the model's back.
    _pairs: dict[tuple[int, int], dict[str, int]] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _touching: dict[int, set[int]] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _indexed: dict[int, Relation] | None = field(
        default=None, init=False, repr=False, compare=False)
    _indexed_len: int = field(default=-1, init=False, repr=False, compare=False)
    _max_relation_id: int | None = field(default=None, init=False, repr=False, compare=False)
    _free_hint: int = field(default=1, init=False, repr=False, compare=False)  # no free id below

    # ---- relation index --------------------------------------------------------------------
    def _index(self) -> None:
        """Make the index match ``relations`` (a no-op unless it was changed directly)."""
        if self._indexed is self.relations and self._indexed_len == len(self.relations):
            return
        self._pairs, self._touching = {}, {}
        for rel in self.relations.values():
            self._index_add(rel)
        self._indexed, self._indexed_len = self.relations, len(self.relations)
        self._max_relation_id, self._free_hint = None, 1

    def _index_add(self, rel: Relation) -> None:
        self._pairs.setdefault((rel.subject_id, rel.object_id), {}).setdefault(
            rel.predicate, rel.id)
        for bid in (rel.subject_id, rel.object_id):
            self._touching.setdefault(bid, set()).add(rel.id)

    def _index_drop(self, rel: Relation) -> None:
        key = (rel.subject_id, rel.object_id)
        preds = self._pairs.get(key)
        if preds is not None and preds.get(rel.predicate) == rel.id:
            del preds[rel.predicate]
            if not preds:
                del self._pairs[key]
        for bid in (rel.subject_id, rel.object_id):
            ids = self._touching.get(bid)
            if ids is not None:
                ids.discard(rel.id)
                if not ids:
                    del self._touching[bid]

    def _index_synced(self) -> None:
        self._indexed, self._indexed_len = self.relations, len(self.relations)

    def related_pairs(self) -> set[tuple[int, int]]:
        """Every ordered (subject id, object id) that has at least one relation."""
        self._index()
        return set(self._pairs)

    # ---- ids -------------------------------------------------------------------------------
    def next_box_id(self) -> int:
        return max(self.boxes, default=0) + 1

    def next_relation_id(self) -> int:
        """One past the highest id (O(1) while relations are only added); when that would pass
        MAX_ID, the lowest free id."""
        self._index()
        if self._max_relation_id is None:
            self._max_relation_id = max(self.relations, default=0)
        if self._max_relation_id < MAX_ID:
            return self._max_relation_id + 1
        free = self._free_hint  # amortised O(1): the hint only moves up while ids are added
        while free in self.relations:
            free += 1
        if free > MAX_ID:
            raise ModelError("no relation id left")
        self._free_hint = free
        return free

    def _note_relation_id(self, relation_id: int) -> None:
        if self._max_relation_id is not None and relation_id > self._max_relation_id:
            self._max_relation_id = relation_id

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
        if not 0 < box_id <= MAX_ID:
            raise ModelError(f"box id {box_id} must be between 1 and {MAX_ID}")
        x1, y1, x2, y2 = normalize_rect(rect, self.width, self.height)
        box = Box(box_id, label, x1, y1, x2, y2, difficult=difficult)
        self.boxes[box_id] = box
        return box

    def insert_box(self, box: Box) -> None:
        """Put back a box object (undo of a delete) with its original id."""
        if box.id in self.boxes or not 0 < box.id <= MAX_ID:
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
        """The relations touching a box, in id order."""
        self._index()
        return [self.relations[r] for r in sorted(self._touching.get(box_id, ()))]

    def remove_box(self, box_id: int) -> tuple[Box, list[Relation]]:
        """Remove a box and every relation touching it; returns both so undo can restore them."""
        box = self.box(box_id)
        gone = self.relations_of(box_id)
        for rel in gone:
            self.remove_relation(rel.id)
        del self.boxes[box_id]
        return box, gone

    # ---- relations -------------------------------------------------------------------------
    def find_relation(self, subject_id: int, predicate: str, object_id: int) -> Relation | None:
        self._index()
        rid = self._pairs.get((subject_id, object_id), {}).get(predicate)
        return None if rid is None else self.relations[rid]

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
        rel = Relation(relation_id, subject_id, predicate, object_id, flag)
        self.insert_relation(rel, checked=True)
        return rel

    def insert_relation(self, rel: Relation, checked: bool = False) -> None:
        """Put back a relation object (undo of a delete) with its original id."""
        if not checked:
            self.check_relation(rel.subject_id, rel.predicate, rel.object_id)
        if rel.id in self.relations:
            raise ModelError(f"relation id {rel.id} already exists")
        if not 0 < rel.id <= MAX_ID:
            raise ModelError(f"relation id {rel.id} must be between 1 and {MAX_ID}")
        self._index()
        self.relations[rel.id] = rel
        self._index_add(rel)
        self._index_synced()
        self._note_relation_id(rel.id)

    def relation(self, relation_id: int) -> Relation:
        try:
            return self.relations[relation_id]
        except KeyError:
            raise ModelError(f"no relation with id {relation_id}") from None

    def remove_relation(self, relation_id: int) -> Relation:
        rel = self.relation(relation_id)
        self._index()
        del self.relations[rel.id]
        self._index_drop(rel)
        self._index_synced()
        if rel.id == self._max_relation_id:
            self._max_relation_id = None  # recomputed when the next new id is asked for
        self._free_hint = min(self._free_hint, rel.id)
        return rel

    def set_predicate(self, relation_id: int, predicate: str) -> Relation:
        rel = self.relation(relation_id)
        self.check_relation(rel.subject_id, predicate, rel.object_id, ignore_id=rel.id)
        self._index_drop(rel)
        rel.predicate = predicate
        self._index_add(rel)
        return rel

    def reverse_relation(self, relation_id: int) -> Relation:
        rel = self.relation(relation_id)
        self.check_relation(rel.object_id, rel.predicate, rel.subject_id, ignore_id=rel.id)
        self._index_drop(rel)
        rel.subject_id, rel.object_id = rel.object_id, rel.subject_id
        self._index_add(rel)
        return rel

    # ---- misc ------------------------------------------------------------------------------
    def sort_by_id(self) -> None:
        """Restore id order after an undo re-inserted items, so saved files stay in order."""
        self.boxes = dict(sorted(self.boxes.items()))
        self._index()
        self.relations = dict(sorted(self.relations.items()))
        self._index_synced()  # same relations, new order: the index still holds

    def copy(self) -> ImageAnnotation:
        """An independent copy (the relation index is rebuilt lazily from the copied dicts)."""
        return copy.deepcopy(self)

    def is_empty(self) -> bool:
        return not self.boxes and not self.relations and not self.unresolved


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
