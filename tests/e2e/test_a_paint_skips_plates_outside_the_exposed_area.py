"""Zoomed in on a frame, the canvas writes only the predicate plates on screen: the arrow layer
skips the plates outside the area being painted (it wrote every plate of the frame, clipped
away off screen, on every paint)."""

from dense_helpers import write_grid
from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication

from labelimg_rel.gui.canvas.items import Plate


def test_a_paint_skips_plates_outside_the_exposed_area(make_window, tmp_path, monkeypatch, qtbot):
    write_grid(tmp_path / "img", 10, all_pairs=True)
    window = make_window(tmp_path / "img")
    window.loader.settle()  # the sharp frame in: no repaint of its own comes mid-test
    scene, view = window.scene, window.view
    assert len(scene.arrows) == 90 and not scene.arrow_layer.dense()
    written: list[Plate] = []
    paint, parts = Plate.paint, Plate.parts

    def painted(plate, painter, fill=None):  # one plate drawn by itself
        if plate.direction:  # an arrow's plate (box labels have none)
            written.append(plate)
        paint(plate, painter, fill)

    def batched(plate, at, fill=None):  # one plate of a batch the layer draws
        written.append(plate)
        return parts(plate, at, fill)

    monkeypatch.setattr(Plate, "paint", painted)
    monkeypatch.setattr(Plate, "parts", batched)
    for _ in range(3):
        key(window, Qt.Key_Equal, Qt.ControlModifier)  # zoom in
    view.centerOn(scene.boxes[1].scene_rect_now().center())
    QApplication.processEvents()
    view.viewport().repaint()  # what was pending at the old zoom is painted now, not after
    written.clear()
    key(window, Qt.Key_Equal, Qt.ControlModifier)  # zoom in once more: the layer draws anew
    qtbot.waitUntil(lambda: bool(written))  # on a loaded machine the paint may come late
    QApplication.processEvents()
    shown = [a for a in scene.arrows.values() if a.plate_shown()]
    visible = view.mapToScene(view.viewport().rect()).boundingRect()
    on_screen = {a.tag for a in shown if a.label_rect().intersects(visible)}
    assert written, "the zoomed frame was painted with its plates"
    assert set(written) <= on_screen
    assert len(on_screen) < len(shown)  # some plates were off screen, and not written
