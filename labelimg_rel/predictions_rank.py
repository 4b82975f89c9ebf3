"""Frames ranked by how much a model and the labels disagree (Qt-free).

One state, observed by three views: the Predictions dock fills the ranking and has a checkbox
for it, the Files list sorts by it (its Order box), and N (the actions table) steps down it
while it is ``active``. ``available`` says predictions are loaded, so a ranking can be made.
"""

from __future__ import annotations

from collections.abc import Callable


class FrameRanking:
    def __init__(self) -> None:
        self.available = False  # predictions are loaded for the open folder
        self.active = False  # the Files list sorts by the ranking and N steps down it
        self.order: list[str] = []  # ranked frames, most disagreement first
        self.counts: dict[str, int] = {}  # frame -> disagreements, for ranked frames
        self._rank: dict[str, int] = {}
        self.observers: list[Callable[[], None]] = []

    @property
    def ranked(self) -> bool:
        return bool(self.order)

    def _changed(self) -> None:
        for observer in list(self.observers):
            observer()

    def set_available(self, on: bool) -> None:
        """Predictions loaded (True) or dropped (False: the ranking goes, and stops ruling)."""
        self.available = on
        if not on:
            self.order, self.counts, self._rank, self.active = [], {}, {}, False
        self._changed()

    def set_active(self, on: bool) -> None:
        on = bool(on) and self.available
        if on != self.active:
            self.active = on
            self._changed()

    def set_counts(self, counts: list[tuple[str, int]]) -> None:
        """A new ranking: (frame, disagreements); most first, ties in the given order."""
        ranked = sorted(enumerate(counts), key=lambda ic: (-ic[1][1], ic[0]))
        self.order = [name for _i, (name, _n) in ranked]
        self.counts = dict(counts)
        self._rank = {n: i for i, n in enumerate(self.order)}
        self._changed()

    def clear(self) -> None:
        if self.order:
            self.order, self.counts, self._rank = [], {}, {}
            self._changed()

    def rank_of(self, name: str) -> int | None:
        """0 for the frame that disagrees most; None for a frame not ranked."""
        return self._rank.get(name)

    def next_after(self, current: str | None) -> str | None:
        """N: the next frame with disagreements down the ranking after ``current`` (from the
        top after the last, or when ``current`` is not ranked); None when no other frame
        disagrees."""
        names = [n for n in self.order if self.counts.get(n)]
        if current in names:
            after = names.index(current) + 1
            names = names[after:] + names[:after]
        rest = [n for n in names if n != current]
        return rest[0] if rest else None
