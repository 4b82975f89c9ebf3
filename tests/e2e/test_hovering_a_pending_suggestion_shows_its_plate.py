"""On a dense frame the suggestions' plates are thinned out (none covers another or a box
label: 870 of them were one unreadable pile, and most of G's frame); the pointer on a
suggestion's dashed line writes its plate and its tooltip names the triple, though no canvas
item is behind it."""

from dense_helpers import point_on, write_grid
from gui_helpers import key, to_view
from PyQt5.QtCore import QEvent, QPoint, Qt
from PyQt5.QtGui import QHelpEvent
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QToolTip

from labelimg_rel.gui.canvas.plate_layout import any_overlap


def _box(r):
    return (r.left(), r.top(), r.right(), r.bottom())


def test_hovering_a_pending_suggestion_shows_its_plate(make_window, tmp_path):
    write_grid(tmp_path / "img", 30)
    window = make_window(tmp_path / "img")
    scene, layer = window.scene, window.scene.arrow_layer
    key(window, Qt.Key_G)
    assert len(scene.pending_items) == 870 and layer.dense()
    written = layer.plates_written()
    assert 10 < len(written) < 870
    labels = [_box(r) for r in scene.ensure_layout().label_rects.values()]
    assert any_overlap([_box(a.anchor_rect()) for a in written] + labels) is None

    arrow, (x, y) = next((a, p) for a in scene.pending_items.values() if a not in written
                         and (p := point_on(window, a)) is not None)
    port = window.view.viewport()
    QTest.mouseMove(port, to_view(window, x, y))
    QApplication.processEvents()
    assert arrow.hovered and arrow in layer.plates_written()
    at = to_view(window, x, y)
    QApplication.sendEvent(port, QHelpEvent(QEvent.ToolTip, at, port.mapToGlobal(at)))
    predicate = window.suggestions.predicate(*arrow.pair)
    s, o = arrow.pair
    assert f"#{s} {predicate} " in QToolTip.text() and f"#{o}" in QToolTip.text()

    QTest.mouseMove(port, QPoint(2, 2))  # off every arrow: the plate goes with the pointer
    QApplication.processEvents()
    assert not arrow.hovered and arrow not in layer.plates_written()
