"""What a component needs to tell the user something: a status-bar message or an error box.

Components take a :class:`Reporter` instead of the window, so none of them knows which window
(or which status bar) shows what they say; any object with these two methods will do (the
window's is services.StatusReporter).
"""

from __future__ import annotations

from typing import Protocol


class Reporter(Protocol):
    def message(self, text: str, timeout: int = 0) -> None: ...

    def error(self, title: str, text: str) -> object: ...
