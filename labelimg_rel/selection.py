"""Which boxes and relations are selected: one state the canvas, the panels and the editor share.

The canvas used to be the only place that knew (its QGraphicsScene's selected items), so every
panel asked the scene. Here the selection is a plain observable object: the canvas mirrors what
the user clicks into it and applies what a panel sets back onto its items, and the panels read
it. It holds ids only, in the order they were selected.
"""

from __future__ import annotations

from collections.abc import Iterable

from .observed import Observed


class Selection(Observed):
    def __init__(self) -> None:
        super().__init__()
        self._boxes: tuple[int, ...] = ()
        self._relations: tuple[int, ...] = ()

    @property
    def boxes(self) -> list[int]:
        return list(self._boxes)

    @property
    def relations(self) -> list[int]:
        return list(self._relations)

    def __bool__(self) -> bool:
        return bool(self._boxes or self._relations)

    def set(self, boxes: Iterable[int] = (), relations: Iterable[int] = ()) -> bool:
        """Select exactly these (duplicates kept once, first place kept); True if it changed."""
        new_boxes = tuple(dict.fromkeys(boxes))
        new_relations = tuple(dict.fromkeys(relations))
        if (new_boxes, new_relations) == (self._boxes, self._relations):
            return False
        self._boxes, self._relations = new_boxes, new_relations
        self._notify()
        return True

    def clear(self) -> bool:
        return self.set()

    def forget(self, boxes: Iterable[int] = (), relations: Iterable[int] = ()) -> bool:
        """Deleted boxes or relations leave the selection; the rest stays selected."""
        gone_boxes, gone_relations = set(boxes), set(relations)
        return self.set([b for b in self._boxes if b not in gone_boxes],
                        [r for r in self._relations if r not in gone_relations])
