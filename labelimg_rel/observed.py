"""The one way the Qt-free models tell their views they changed: a list of callbacks.

Models (selection, camera session, carried boxes, calibration clicks) stay free of Qt signals so
they can be used and tested without an application; a view registers a callback and redraws
from the model's state, which the callback does not carry.
"""

from __future__ import annotations

from collections.abc import Callable


class Observed:
    def __init__(self) -> None:
        self._observers: list[Callable[[], None]] = []

    def observe(self, callback: Callable[[], None]) -> None:
        """``callback()`` after each change the model announces."""
        self._observers.append(callback)

    def _notify(self) -> None:
        for callback in list(self._observers):  # a callback may register another
            callback()
