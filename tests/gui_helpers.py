"""Real input for GUI tests: mouse events on the view's viewport and answers to modal dialogs."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from PyQt5.QtCore import QEvent, QMetaObject, QPoint, QPointF, Qt, QTimer
from PyQt5.QtGui import QMouseEvent
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QAbstractButton, QApplication, QFileDialog, QLineEdit, QMessageBox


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


def key(window, k, modifiers=Qt.NoModifier, widget=None) -> None:
    """A key on the canvas, or on ``widget`` (window shortcuts see it too, as for a real key
    press)."""
    for _ in range(400):  # a closed dialog hands activation back late
        if QApplication.activeWindow() is window:
            break
        window.activateWindow()
        QTest.qWait(5)
    target = widget if widget is not None else window.view
    target.setFocus()
    QTest.keyClick(target, k, modifiers)


def answer_next_dialog(text: str | None = None, keys: tuple = (Qt.Key_Return,),
                       geometry: bool = False, timeout_s: float = 10.0) -> list:
    """Type into the next modal dialog and press keys; returns a list filled with its title
    (with ``geometry``: (title, frame rect)). Gives up after ``timeout_s``: a dialog that
    never came must not be answered in a later test."""
    seen: list = []
    deadline = time.monotonic() + timeout_s

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is None:
            if time.monotonic() < deadline:
                QTimer.singleShot(10, act)
            return
        seen.append((dlg.windowTitle(), dlg.frameGeometry()) if geometry else dlg.windowTitle())
        focus = dlg.focusWidget() or dlg
        if text:
            QTest.keyClicks(focus, text)
        for k in keys:
            QTest.keyClick(dlg.focusWidget() or dlg, k)

    QTimer.singleShot(0, act)
    return seen


class Answers:
    """Answers the next modal message boxes and file dialogs in order, as a user would: a
    button's object name (our dialogs), a QMessageBox.StandardButton, a Path typed into a file
    dialog, or a function to call while the next dialog is open. ``seen`` gets (title, text and
    informative text) of each dialog answered; a dialog of the wrong kind is rejected and noted.
    """

    def __init__(self, *answers, timeout_s: float = 20.0) -> None:
        self.pending = list(answers)
        self.seen: list[tuple[str, str]] = []
        self._last = None
        self._deadline = time.monotonic() + timeout_s
        QTimer.singleShot(0, self._act)

    @property
    def done(self) -> bool:
        return not self.pending

    def _act(self) -> None:
        if not self.pending or time.monotonic() > self._deadline:
            return
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, (QMessageBox, QFileDialog)) or dlg is self._last \
                or not dlg.isVisible():  # other dialogs are driven by the test itself
            QTimer.singleShot(10, self._act)
            return
        while self.pending and callable(self.pending[0]):
            self.pending.pop(0)()  # something the user does while the dialog is open
        if not self.pending:
            return
        self._last, answer = dlg, self.pending.pop(0)
        if isinstance(dlg, QFileDialog) and isinstance(answer, Path):
            self.seen.append((dlg.windowTitle(), str(answer)))
            dlg.findChild(QLineEdit, "fileNameEdit").setText(str(answer))  # typed in full
            QMetaObject.invokeMethod(dlg, "accept")  # protected in C++-made (static) dialogs
        elif isinstance(dlg, QMessageBox) and not isinstance(answer, Path):
            self.seen.append((dlg.windowTitle(), f"{dlg.text()}\n{dlg.informativeText()}"))
            button = dlg.findChild(QAbstractButton, answer) if isinstance(answer, str) \
                else dlg.button(answer)
            if button is None:
                self.seen.append(("UNEXPECTED no button", repr(answer)))
                self.pending.clear()
                dlg.reject()
                return
            button.click()
        else:
            self.seen.append(("UNEXPECTED " + dlg.windowTitle(), repr(answer)))
            self.pending.clear()
            dlg.reject()
            return
        QTimer.singleShot(10, self._act)


def draw_box(window, label: str, start=(40, 40), end=(160, 140)) -> None:
    answer_next_dialog(label)
    key(window, Qt.Key_W)
    drag(window, start, end)


def two_boxes_picked(make_window, folder: Path, labels=("red container", "orange container")):
    """A window on one blank 400x300 frame in ``folder`` with two boxes drawn and picked as
    subject (#1) and object (#2), as a user does before pressing a predicate key."""
    from conftest import make_image

    make_image(folder / "a.png", (400, 300))
    window = make_window(folder)
    draw_box(window, labels[0], (40, 40), (160, 140))
    draw_box(window, labels[1], (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    return window


def export_from_menu(window, out, sgg: bool = False) -> None:
    """File → Export Visual Genome… with the dialog filled in as a user would (folder, h5)."""
    from labelimg_rel.gui.export_dialog import ExportDialog

    def fill() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, ExportDialog):
            QTimer.singleShot(10, fill)
            return
        dlg.out.setText(str(out))
        dlg.sgg.setChecked(sgg)
        dlg.accept()

    QTimer.singleShot(0, fill)
    window.acts.export.trigger()


def on_screen(widget) -> np.ndarray:
    """What ``widget`` shows right now, as (h, w, 3) uint8 RGB: read from its window's backing
    store after pending paints, not re-rendered (``grab()`` would paint afresh and hide ghosts
    that a partial repaint left behind)."""
    from PyQt5.QtGui import QImage

    for _ in range(3):
        QApplication.processEvents()
        QTest.qWait(5)
    window = widget.window()
    top = widget.mapTo(window, QPoint(0, 0))
    image = QApplication.primaryScreen().grabWindow(window.winId(), top.x(), top.y(),
                                                    widget.width(), widget.height()).toImage()
    image = image.convertToFormat(QImage.Format_RGB888)
    data = np.frombuffer(image.constBits().asstring(image.sizeInBytes()), dtype=np.uint8)
    return data.reshape(image.height(), image.bytesPerLine())[:, :image.width() * 3] \
        .reshape(image.height(), image.width(), 3).copy()


def pan(window, start: QPoint, delta: QPoint, steps: int = 4) -> None:
    """Middle-drag the canvas by ``delta`` viewport pixels, painting after every step as a
    real pan does."""
    vp = window.view.viewport()
    QTest.mousePress(vp, Qt.MiddleButton, Qt.NoModifier, start)
    p = start
    for i in range(1, steps + 1):
        p = start + delta * i / steps
        QApplication.sendEvent(vp, QMouseEvent(QEvent.MouseMove, QPointF(p), Qt.MiddleButton,
                                               Qt.MiddleButton, Qt.NoModifier))
        QApplication.processEvents()
    QTest.mouseRelease(vp, Qt.MiddleButton, Qt.NoModifier, p)
