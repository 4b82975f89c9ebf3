"""Whether leaving an image saves its edits without asking (LabelImg's "Auto Save mode").

One source of truth: the preference itself. The menu toggle used to hold a second copy (its
checked state, read by the save flow) that a programmatic ``setChecked`` changed without the
preference following. This model reads and writes the preference store and tells its observers
(the toggle) when the value changes.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

KEY = "autosave"
DEFAULT = True  # LabelImg-Rel saves on image change unless told not to


class FlagStore(Protocol):
    """Where a boolean preference lives (gui/settings.py's Preferences, a dict in tests)."""

    def flag(self, key: str, default: bool) -> bool: ...

    def set_flag(self, key: str, value: bool) -> None: ...


class Autosave:
    def __init__(self, store: FlagStore) -> None:
        self._store = store
        self._observers: list[Callable[[bool], None]] = []

    def observe(self, callback: Callable[[bool], None]) -> None:
        """``callback(on)`` after every change of the value."""
        self._observers.append(callback)

    @property
    def on(self) -> bool:
        return self._store.flag(KEY, DEFAULT)

    def __bool__(self) -> bool:
        return self.on

    def set(self, on: bool) -> bool:
        """Store ``on``; True if that changed it (observers are told only then)."""
        on = bool(on)
        if on == self.on:
            return False
        self._store.set_flag(KEY, on)
        for callback in list(self._observers):
            callback(on)
        return True
