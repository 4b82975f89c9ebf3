"""Real input for GUI tests: mouse events on the view's viewport and answers to modal dialogs."""

from __future__ import annotations

from PyQt5.QtCore import QEvent, QPoint, QPointF, Qt, QTimer
from PyQt5.QtGui import QMouseEvent
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication


def to_view(window, x: float, y: float) -> QPoint:
    return window.view.mapFromScene(QPointF(x, y))


def box_centre(window, box_id: int) -> tuple[float, float]:
    return window.doc.ann.boxes[box_id].center


def click(window, x: float, y: float, button=Qt.LeftButton, modifiers=Qt.NoModifier) -> None:
    QTest.mouseClick(window.view.viewport(), button, modifiers, to_view(window, x, y))


def click_box(window, box_id: int, **kw) -> None:
    """Click inside the box, in its upper quarter: clear of arrows running through the centre."""
    box = window.doc.ann.boxes[box_id]
    click(window, box.center[0], box.ymin + box.height * 0.22, **kw)


def drag(window, start: tuple[float, float], end: tuple[float, float], button=Qt.LeftButton,
         steps: int = 6) -> None:
    """Press, move with the button held (QTest.mouseMove cannot hold buttons), release."""
    vp = window.view.viewport()
    p0, p1 = to_view(window, *start), to_view(window, *end)
    QTest.mousePress(vp, button, Qt.NoModifier, p0)
    for i in range(1, steps + 1):
        p = p0 + (p1 - p0) * i / steps
        ev = QMouseEvent(QEvent.MouseMove, QPointF(p), button, button, Qt.NoModifier)
        QApplication.sendEvent(vp, ev)
    QTest.mouseRelease(vp, button, Qt.NoModifier, p1)


def key(window, k, modifiers=Qt.NoModifier) -> None:
    """A key on the canvas (window shortcuts and canvas keys both see it)."""
    for _ in range(400):  # a closed dialog hands activation back late
        if QApplication.activeWindow() is window:
            break
        window.activateWindow()
        QTest.qWait(5)
    window.view.setFocus()
    QTest.keyClick(window.view, k, modifiers)


def answer_next_dialog(text: str | None = None, keys: tuple = (Qt.Key_Return,)) -> list:
    """Type into the next modal dialog and press keys; returns a list filled with its title."""
    seen: list = []

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is None:
            QTimer.singleShot(10, act)
            return
        seen.append(dlg.windowTitle())
        focus = dlg.focusWidget() or dlg
        if text:
            QTest.keyClicks(focus, text)
        for k in keys:
            QTest.keyClick(dlg.focusWidget() or dlg, k)

    QTimer.singleShot(0, act)
    return seen
