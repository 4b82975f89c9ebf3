"""A held D or A: the keys that queued up behind one switch make one switch, not one each.

An auto-repeating key comes every 30-40 ms. When a switch takes longer (a loaded machine, a
slow disk), the window system queues the repeats, and each used to open its image in full (read
the file, rebuild the canvas, review) before any frame was painted: the canvas fell further
behind with every key (5 s after a 10 s hold at load 3). Now an auto-repeat that arrives while
the last switch's frame is still unpainted only moves the target of one pending switch, made
once the queued keys are read (a zero timer), or, while that frame waits for its pixels, once
it is painted: a decode slower than the key's period was cancelled by every next key, and no
frame showed until the key was let go. Any other key or click first makes the pending switch,
so it acts on the image the user sees next. A single press switches at once, as before.
"""

from __future__ import annotations

from collections.abc import Callable

from PyQt5.QtCore import QCoreApplication, QEvent, QObject, QTimer
from PyQt5.QtGui import QKeyEvent

from .canvas.view import CanvasView

_INPUT = {QEvent.Type.KeyPress, QEvent.Type.ShortcutOverride, QEvent.Type.MouseButtonPress,
          QEvent.Type.MouseButtonDblClick, QEvent.Type.Wheel}


def farthest(neighbour: Callable[[str, int], str | None], name: str,
             delta: int) -> tuple[str | None, int]:
    """The image ``delta`` steps from ``name``, or the farthest one there is that way (a
    held key past the last image stops on it), and the steps actually taken."""
    sign = 1 if delta > 0 else -1
    while delta:
        target = neighbour(name, delta)
        if target is not None:
            return target, delta
        delta -= sign
    return None, 0


class HeldStep(QObject):
    """``defer(delta)``: True when this step joined a pending switch (made later by
    ``switch(total delta)``); False: the caller switches now."""

    def __init__(self, view: CanvasView, switch: Callable[[int], None],
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.view, self._switch = view, switch
        self.pending = 0  # steps waiting for the one switch
        self.joined = 0  # keys that joined a pending switch instead of switching (tests)
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.timeout.connect(self.flush)

    def defer(self, delta: int) -> bool:
        if not self.pending and not (self.view.key_repeating and self.view.frame_unpainted()):
            return False
        if not self.pending:
            app = QCoreApplication.instance()
            if app is not None:  # other input waiting acts on the image it will see
                app.installEventFilter(self)
            if self.view.frame_held():  # its pixels are coming: show them first
                self.view.after_paint(self.flush)
            else:
                self._timer.start(0)  # after the keys already queued are read
        self.pending += delta
        self.joined += 1
        return True

    def flush(self) -> None:
        """Make the pending switch now (nothing when none is pending)."""
        self._timer.stop()
        delta, self.pending = self.pending, 0
        app = QCoreApplication.instance()
        if app is not None:
            app.removeEventFilter(self)
        if delta:
            self._switch(delta)

    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        if event is not None and event.type() in _INPUT and not (
                isinstance(event, QKeyEvent) and event.isAutoRepeat()):
            self.flush()
        return False
