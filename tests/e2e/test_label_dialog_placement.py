"""The label dialog opens at one predictable place beside the new box (right of it when there is
room on the canvas, else left), never over the box and never over the docks."""

import time

from gui_helpers import drag, key
from PyQt5.QtCore import QPointF, QRect, Qt, QTimer
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QDockWidget

from labelimg_rel.gui.dialogs import MARGIN
from tests.conftest import make_image


def _measure_and_answer(result: dict, label: str) -> None:
    deadline = time.monotonic() + 10  # a dialog that never came is not answered later

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is None or not dlg.isVisible():
            if time.monotonic() < deadline:
                QTimer.singleShot(10, act)
            return
        QTest.qWait(10)
        result.setdefault("geometry", []).append(dlg.frameGeometry())
        QTest.keyClicks(dlg.focusWidget() or dlg, label)
        QTest.keyClick(dlg.focusWidget() or dlg, Qt.Key_Return)

    QTimer.singleShot(0, act)


def _on_screen(window, x1, y1, x2, y2) -> QRect:
    vp = window.view.viewport()
    a = vp.mapToGlobal(window.view.mapFromScene(QPointF(x1, y1)))
    b = vp.mapToGlobal(window.view.mapFromScene(QPointF(x2, y2)))
    return QRect(a, b)


def _draw(window, result, start, end) -> QRect:
    _measure_and_answer(result, "cup")
    key(window, Qt.Key_W)
    drag(window, start, end)
    box = window.doc.ann.boxes[max(window.doc.ann.boxes)]
    return _on_screen(window, box.xmin, box.ymin, box.xmax, box.ymax)


def _docks(window) -> list[QRect]:
    return [QRect(d.mapToGlobal(d.rect().topLeft()), d.size())
            for d in window.findChildren(QDockWidget) if d.isVisible() and not d.isFloating()]


def test_label_dialog_opens_beside_each_new_box_never_over_the_docks(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (600, 400))
    window = make_window(tmp_path / "img")
    window.resize(800, 600)  # the offscreen screen
    QTest.qWait(20)
    window.view.fit_window()
    result: dict = {}
    # A box on the left: the dialog goes right of it, at its height.
    first = _draw(window, result, (30, 150), (90, 220))
    # A box at the canvas's right edge, beside the Predicates dock: left of it, not over the dock.
    second = _draw(window, result, (520, 150), (590, 220))
    # Another on the left: the same place as the first, beside its box.
    third = _draw(window, result, (30, 280), (90, 350))
    geos = result["geometry"]
    assert len(geos) == 3 and len(window.doc.ann.boxes) == 3
    for geo, box in zip(geos, (first, second, third), strict=True):
        assert not geo.intersects(box)
        for dock in _docks(window):
            assert not geo.intersects(dock), (geo, dock)
    for geo, box in ((geos[0], first), (geos[2], third)):
        assert box.right() < geo.left() <= box.right() + 2 * MARGIN  # right beside it
    assert geos[1].right() < second.left()  # no room on the right: left of it
    assert abs(geos[0].left() - geos[2].left()) <= 2  # one predictable place, box after box
