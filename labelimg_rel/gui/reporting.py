"""What a component needs to tell the user something: a status-bar message or an error box.

Components take a :class:`Reporter` instead of the window, so none of them knows which window
(or which status bar) shows what they say; any object with these two methods will do.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol


class Reporter(Protocol):
    def message(self, text: str, timeout: int = 0) -> None: ...

    def error(self, title: str, text: str) -> object: ...


class CallbackReporter:
    """A :class:`Reporter` over two callables (the window's status bar and error box)."""

    def __init__(self, message: Callable[[str, int], None],
                 error: Callable[[str, str], object]) -> None:
        self._message, self._error = message, error

    def message(self, text: str, timeout: int = 0) -> None:
        self._message(text, timeout)

    def error(self, title: str, text: str) -> object:
        return self._error(title, text)
