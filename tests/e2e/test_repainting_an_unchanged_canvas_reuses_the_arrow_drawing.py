"""A repaint that changes no arrow (an expose, the mouse over the image, another item's
update) shows the arrow layer's last drawing instead of drawing every arrow and plate again
(3,000 arrows took 12 ms a paint); a change to an arrow still draws anew."""

from dense_helpers import write_grid
from gui_helpers import click_box
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication

from labelimg_rel.gui.canvas.arrow_layer import ArrowLayer


def test_repainting_an_unchanged_canvas_reuses_the_arrow_drawing(make_window, tmp_path,
                                                                  monkeypatch):
    write_grid(tmp_path / "img", 6, all_pairs=True)
    window = make_window(tmp_path / "img")
    drawn: list[int] = []
    paint = ArrowLayer.paint

    def counted(layer, painter, option, widget=None):
        drawn.append(1)
        paint(layer, painter, option, widget)

    monkeypatch.setattr(ArrowLayer, "paint", counted)
    port = window.view.viewport()
    quiet = 0
    for _ in range(100):  # let the window finish what follows a new image (review, docks)
        QTest.qWait(30)
        drawn.clear()
        port.repaint()
        quiet = 0 if drawn else quiet + 1
        if quiet == 5:
            break
    for _ in range(3):
        port.repaint()  # the whole canvas painted again, nothing changed
    assert drawn == []
    window.scene.boxes[2].update()  # another item repainted under the arrows
    QApplication.processEvents()
    assert drawn == []
    click_box(window, 1)  # a focused box restyles its arrows: drawn anew
    QApplication.processEvents()
    assert drawn
