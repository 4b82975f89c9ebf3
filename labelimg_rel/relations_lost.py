"""Relations stripped by another tool: found from the history and put back on the same boxes.

LabelImg (1.8.6) shows our boxes but its save (Ctrl+S, or Space: verify) rewrites the file from
its own shapes: every ``<relation>``, ``<id>`` and ``<robot_position>`` is gone. Other VOC tools
(CVAT's VOC export, Roboflow, labelme's converters) do the same. The history keeps what our
writers wrote, so when the file on disk is not the newest kept version, has no relations, and
that version had some on boxes that are still there, they can come back.

Boxes are matched by label and IoU (at least ``IOU_MIN``, best pairs first), each reported; a
relation is restored when both its boxes are matched. The restored annotation keeps the boxes
as the other tool left them (moved boxes stay moved), gets the kept ids back (so exports keep
their object ids), the relations, and the robot position when the file lost it.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass, field

from .errors import AnnotationFileError
from .history import Version, parse_version, versions
from .model import Box, ImageAnnotation, Relation

IOU_MIN = 0.5


def iou(a: Box, b: Box) -> float:
    ix = max(0, min(a.xmax, b.xmax) - max(a.xmin, b.xmin))
    iy = max(0, min(a.ymax, b.ymax) - max(a.ymin, b.ymin))
    inter = ix * iy
    union = a.width * a.height + b.width * b.height - inter
    return inter / union if union > 0 else 0.0


@dataclass
class BoxMatch:
    current_id: int
    label: str
    previous_id: int | None  # None: no kept box with this label overlaps enough
    iou: float = 0.0

    def describe(self) -> str:
        if self.previous_id is None:
            return f"box #{self.current_id} {self.label!r}: no match in the kept version"
        return (f"box #{self.current_id} {self.label!r} = kept #{self.previous_id} "
                f"(IoU {self.iou:.2f})")


@dataclass
class RelationsLost:
    """What the kept ``version`` had that the file lost, and how it maps onto today's boxes."""

    version: Version
    previous: ImageAnnotation
    matches: list[BoxMatch] = field(default_factory=list)  # one per current box, file order
    restorable: list[Relation] = field(default_factory=list)  # in the kept version's ids
    unplaceable: int = 0  # relations of the version with an end that matches no box now
    robot_position: bool = False  # the file lost a robot position the version had

    def message(self) -> str:
        more = f" ({self.unplaceable} more name boxes no longer there)" if self.unplaceable \
            else ""
        return (f"saved by another tool without relations: {len(self.restorable)} relations "
                f"can be restored{more} from version #{self.version.index} "
                f"({self.version.writer}); `labelimg-rel history FILE --restore-relations`")


def match_boxes(current: ImageAnnotation, previous: ImageAnnotation,
                iou_min: float = IOU_MIN) -> list[BoxMatch]:
    """Each current box's kept counterpart: same label, IoU >= ``iou_min``, best pairs first
    (each kept box used once)."""
    pairs = sorted(((iou(c, p), c.id, p.id) for c in current.boxes.values()
                    for p in previous.boxes.values() if c.label == p.label),
                   key=lambda t: (-t[0], t[1], t[2]))
    taken_c: dict[int, tuple[int, float]] = {}
    taken_p: set[int] = set()
    for score, cid, pid in pairs:
        if score < iou_min:
            break
        if cid not in taken_c and pid not in taken_p:
            taken_c[cid] = (pid, score)
            taken_p.add(pid)
    return [BoxMatch(b.id, b.label, *taken_c.get(b.id, (None, 0.0)))
            for b in current.boxes.values()]


def compare(current: ImageAnnotation, previous: ImageAnnotation, version: Version
            ) -> RelationsLost | None:
    """The loss, when ``current`` has no relations and ``previous`` had some of which at least
    one joins two boxes still there; else None."""
    if current.relations or not previous.relations:
        return None
    matches = match_boxes(current, previous)
    kept = {m.previous_id for m in matches if m.previous_id is not None}
    restorable = [r for r in previous.relations.values()
                  if r.subject_id in kept and r.object_id in kept]
    if not restorable:
        return None
    return RelationsLost(version, previous, matches, restorable,
                         len(previous.relations) - len(restorable),
                         current.robot_position is None and previous.robot_position is not None)


def find_relations_lost(current: ImageAnnotation, path: str, data: bytes | None = None,
                        image_dirs: Sequence[str] = (), image_name: str | None = None
                        ) -> RelationsLost | None:
    """The loss of the file at ``path`` (``current`` as read from it, ``data`` its bytes if the
    caller has them), judged against its newest kept version; None when nothing was lost."""
    if current.relations:
        return None
    kept = versions(path)
    if not kept or not kept[0].relations:
        return None
    if data is None:
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError:
            return None
    if hashlib.sha256(data).hexdigest()[:12] == kept[0].sha:
        return None  # the file is what we wrote: its relations were removed on purpose
    try:
        previous = parse_version(path, kept[0].index, image_dirs, image_name)
    except AnnotationFileError:
        return None
    return compare(current, previous, kept[0])


def restore_relations(current: ImageAnnotation, lost: RelationsLost) -> ImageAnnotation:
    """``current`` with the kept ids, relations and (if lost) robot position put back."""
    out = current.copy()
    by_current = {m.current_id: m.previous_id for m in lost.matches}
    used = {pid for pid in by_current.values() if pid is not None}
    fresh = max([*used, *current.boxes, 0]) + 1
    boxes: dict[int, Box] = {}
    for box in out.boxes.values():
        pid = by_current.get(box.id)
        if pid is None:
            pid, fresh = fresh, fresh + 1
        box.id = pid
        boxes[pid] = box
    out.boxes = boxes
    out.relations = {}
    for rel in lost.restorable:
        out.add_relation(rel.subject_id, rel.predicate, rel.object_id, relation_id=rel.id,
                         flag=rel.flag)
    if lost.robot_position:
        out.robot_position = lost.previous.robot_position
    if not out.unresolved:
        out.unresolved = list(lost.previous.unresolved)
    return out
