"""A box's bounding rect (kept between paints) follows its rect, a resize and the zoom: a stale
one would leave handles or edges unpainted (ghosts) after an edit."""

from PyQt5.QtCore import QRectF
from PyQt5.QtGui import QColor

from labelimg_rel.gui.canvas.items import HANDLE_PX, BoxItem


def test_a_box_s_bounds_follow_its_rect_and_the_zoom(qtbot):
    box = BoxItem(1, QColor(200, 0, 0))
    box.set_model_rect((10, 20, 110, 70))
    m = HANDLE_PX / box.view_scale + 2
    assert box.boundingRect() == QRectF(0, 0, 100, 50).adjusted(-m, -m, m, m)
    box.setRect(QRectF(0, 0, 30, 40))
    assert box.boundingRect() == QRectF(0, 0, 30, 40).adjusted(-m, -m, m, m)
    box.setRect(0, 0, 60, 10)  # the four-number form too
    assert box.boundingRect() == QRectF(0, 0, 60, 10).adjusted(-m, -m, m, m)
    box.set_view_scale(0.25)
    m = HANDLE_PX / 0.25 + 2
    assert box.boundingRect() == QRectF(0, 0, 60, 10).adjusted(-m, -m, m, m)
