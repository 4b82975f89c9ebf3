"""What the window shows besides the annotation: relations suggested but not yet accepted, boxes
the user hid (neither saved, both last one image) and what the live review checks.

Plain observable objects, so the canvas, the relation matrix and the objects list show one state
instead of three copies, and the edit controller reads suggestions without a canvas.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

Pair = tuple[int, int]  # (subject id, object id)
Triple = tuple[int, str, int]  # (subject id, predicate, object id)


class Suggestions:
    """At most one suggested predicate per ordered pair of boxes.

    Observers get ``(added, removed)`` pair lists after every change, so a view touches only
    what changed (accepting one of 89,700 suggestions must not redraw the rest).
    """

    def __init__(self) -> None:
        self._predicates: dict[Pair, str] = {}
        self._observers: list[Callable[[list[Pair], list[Pair]], None]] = []

    def observe(self, callback: Callable[[list[Pair], list[Pair]], None]) -> None:
        self._observers.append(callback)

    def _notify(self, added: list[Pair], removed: list[Pair]) -> None:
        if added or removed:
            for callback in list(self._observers):
                callback(added, removed)

    # ---- reading ------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._predicates)

    def __bool__(self) -> bool:
        return bool(self._predicates)

    def __contains__(self, pair: object) -> bool:
        return pair in self._predicates

    def predicate(self, subject_id: int, object_id: int) -> str | None:
        return self._predicates.get((subject_id, object_id))

    def pairs(self) -> list[Pair]:
        return list(self._predicates)

    def triples(self) -> list[Triple]:
        return [(s, p, o) for (s, o), p in self._predicates.items()]

    # ---- changing -----------------------------------------------------------------------
    def replace(self, triples: Iterable[Triple]) -> None:
        """A new suggestion pass: the old suggestions go, these come (a later duplicate pair
        wins, as one pair cannot carry two suggestions)."""
        removed = list(self._predicates)
        self._predicates = {(s, o): p for s, p, o in triples}
        self._notify(list(self._predicates), removed)

    def clear(self) -> None:
        removed = list(self._predicates)
        self._predicates = {}
        self._notify([], removed)

    def discard(self, pair: Pair) -> None:
        """The pair got a real relation (or the suggestion was accepted)."""
        if self._predicates.pop(pair, None) is not None:
            self._notify([], [pair])

    def discard_pairs(self, pairs: Iterable[Pair]) -> None:
        """Several pairs got relations at once: one notice for all of them."""
        gone = [pair for pair in dict.fromkeys(pairs)
                if self._predicates.pop(pair, None) is not None]
        self._notify([], gone)

    def discard_box(self, box_id: int) -> None:
        """Suggestions were made for the box's old geometry; an edit makes them stale."""
        self.discard_boxes([box_id])

    def discard_boxes(self, box_ids: Iterable[int]) -> None:
        """discard_box for several boxes, with one notice."""
        ids = set(box_ids)
        if not ids or not self._predicates:
            return
        stale = [pair for pair in self._predicates if pair[0] in ids or pair[1] in ids]
        for pair in stale:
            del self._predicates[pair]
        self._notify([], stale)


class BoxVisibility:
    """The boxes hidden from the canvas (a viewing choice: hidden boxes are still saved)."""

    def __init__(self) -> None:
        self._hidden: set[int] = set()
        self._observers: list[Callable[[int | None, bool], None]] = []

    def observe(self, callback: Callable[[int | None, bool], None]) -> None:
        """``callback(box_id, visible)``; ``(None, True)`` after :meth:`reset`."""
        self._observers.append(callback)

    def _notify(self, box_id: int | None, visible: bool) -> None:
        for callback in list(self._observers):
            callback(box_id, visible)

    def is_visible(self, box_id: int) -> bool:
        return box_id not in self._hidden

    def hidden(self) -> frozenset[int]:
        return frozenset(self._hidden)

    def set_visible(self, box_id: int, visible: bool) -> None:
        if visible == (box_id not in self._hidden):
            return
        (self._hidden.discard if visible else self._hidden.add)(box_id)
        self._notify(box_id, visible)

    def reset(self) -> None:
        """Another image: every box shows."""
        had = bool(self._hidden)
        self._hidden.clear()
        if had:
            self._notify(None, True)


@dataclass
class ReviewOptions:
    """What the live review checks beyond consistency; the window keeps it with the prefs."""

    geometry: bool = False  # also flag predicates that the boxes' positions contradict
