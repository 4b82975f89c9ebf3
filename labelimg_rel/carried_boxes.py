"""Carry-forward's offer as a plain object: the boxes carried from the frame just left and the
relations suggested between them, pending until accepted or dropped.

One state for every part of the window: the canvas draws it, Space and Enter ask it whether
anything is pending before doing their usual job, Esc drops it. Planning the offer is plain
geometry (the robot box follows its end effector, relations as G would suggest them), so it is
tested here without a window.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from .effector import DEFAULT_ROBOT_LABEL, follow_effector, suggest_with_effector
from .model import ImageAnnotation, LabelSet
from .observed import Observed

Rect = tuple[int, int, int, int]
Triple = tuple[int, str, int]  # (subject id, predicate, object id)
Pixel = tuple[float, float]

_FRAME_NAME = re.compile(r"\d+([._]\d+)?$")  # stamps (ns, secs.frac, secs_nsecs) or frame_0042


def looks_like_sequence(names: list[str]) -> bool:
    """Frame folders (names are stamps or numbered frames) get carry-forward by default."""
    stems = [os.path.splitext(n)[0] for n in names[:50]]
    return bool(stems) and sum(bool(_FRAME_NAME.search(s)) for s in stems) >= 0.9 * len(stems)


def carried_rects(previous: ImageAnnotation, width: int, height: int,
                  there: Pixel | None = None, here: Pixel | None = None
                  ) -> list[tuple[str, Rect]]:
    """``previous``'s boxes for the next frame (``width`` x ``height``): with the end effector
    known in both frames the robot box follows it (effector.follow_effector); else all stay."""
    if there is None or here is None:
        return [(b.label, b.rect) for b in previous.boxes.values()]
    return [(b.label, follow_effector(b.rect, there, here, width, height)
             if b.label == DEFAULT_ROBOT_LABEL else b.rect) for b in previous.boxes.values()]


def plan_relations(current: ImageAnnotation, boxes: list[tuple[str, Rect]],
                   effector: Pixel | None, labels: LabelSet | None
                   ) -> tuple[list[int], list[Triple]]:
    """The ids ``boxes`` get once added to ``current`` and the relations suggested among them
    by those ids (on a copy: adding to the document gives the same ids in the same order)."""
    preview = current.copy()
    ids = [preview.add_box(label, rect).id for label, rect in boxes]
    known = set(ids)
    return ids, [(s, p, o) for s, p, o in suggest_with_effector(preview, effector=effector,
                                                                labels=labels)
                 if s in known and o in known]


@dataclass(frozen=True)
class CarryOffer:
    source: str | None  # the frame the boxes came from
    boxes: tuple[tuple[str, Rect], ...]
    box_ids: tuple[int, ...]  # the id each box gets when added
    relations: tuple[Triple, ...]  # by those ids

    def indexed_relations(self) -> list[Triple]:
        """The relations by box index (0 = the first carried box): what a preview draws."""
        index = {bid: k for k, bid in enumerate(self.box_ids)}
        return [(index[s], p, index[o]) for s, p, o in self.relations]


class CarriedBoxes(Observed):
    """The pending offer, if any. Observers are called after every change (offer, re-plan,
    take, drop) with no argument: a view redraws from :attr:`offer`."""

    def __init__(self) -> None:
        super().__init__()
        self.offer: CarryOffer | None = None

    @property
    def pending(self) -> bool:
        return self.offer is not None and bool(self.offer.boxes)

    @property
    def boxes(self) -> list[tuple[str, Rect]]:
        return list(self.offer.boxes) if self.offer is not None else []

    @property
    def relations(self) -> list[Triple]:
        return list(self.offer.relations) if self.offer is not None else []

    def set_offer(self, source: str | None, boxes: list[tuple[str, Rect]],
                  box_ids: list[int], relations: list[Triple]) -> None:
        if len(box_ids) != len(boxes):
            raise ValueError(f"{len(boxes)} carried boxes but {len(box_ids)} ids")
        self.offer = (CarryOffer(source, tuple(boxes), tuple(box_ids), tuple(relations))
                      if boxes else None)
        self._notify()

    def replan(self, box_ids: list[int], relations: list[Triple]) -> None:
        """The same boxes, planned again (the frame was edited while they were offered)."""
        if self.offer is not None:
            self.set_offer(self.offer.source, list(self.offer.boxes), box_ids, relations)

    def take(self) -> CarryOffer | None:
        """Accepting: the offer, which is then no longer pending (None if there was none)."""
        offer, self.offer = self.offer, None
        if offer is not None:
            self._notify()
        return offer

    def drop(self) -> bool:
        """Discarding; True if something was pending."""
        return self.take() is not None
