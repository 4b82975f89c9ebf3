"""The Files list's sorting proxy, with a fast sort by the disagreement ranking.

Qt's sort compares rows n log n times, and the plain proxy asks the model's ``data()`` for both
rows' keys at each comparison: on 10,000 frames a new ranking held the window 7-10 s, and a
ranking that follows the threshold sliders sorts again whenever one settles. Here the keys are
read once per ranking (``sorting_by``) and compared from a list (about 1-2 s left on 10,000
frames, the comparisons' own Python calls); outside that, sorting is Qt's own.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from PyQt5.QtCore import QModelIndex, QObject, QSortFilterProxyModel


class RankSortProxy(QSortFilterProxyModel):
    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._keys: list[int] | None = None

    @contextmanager
    def sorting_by(self, keys: list[int]) -> Iterator[None]:
        """Within the block, rows sort by ``keys`` (one per source row, as the model is now)."""
        self._keys = keys
        try:
            yield
        finally:
            self._keys = None

    def lessThan(self, left: QModelIndex, right: QModelIndex) -> bool:  # noqa: N802
        keys = self._keys
        if keys is not None:
            return keys[left.row()] < keys[right.row()]
        return super().lessThan(left, right)
