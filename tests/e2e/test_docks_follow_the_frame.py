"""On D the canvas paints the new frame first and the docks follow it (their rebuild is not on
the path from the key to the frame); a key queued right behind the D still acts on docks that
show the new image."""

from gui_helpers import key
from PyQt5.QtCore import QEvent, QObject, Qt
from PyQt5.QtTest import QTest
from test_one_paint_per_switch import labelled_frames


class Order(QObject):
    """Records 'paint' (the canvas) and 'docks' (the document's views_reset) as they come."""

    def __init__(self, window) -> None:
        super().__init__(window)
        self.seen: list[str] = []
        window.view.viewport().installEventFilter(self)
        window.doc.views_reset.connect(lambda: self.seen.append("docks"))

    def eventFilter(self, obj, event) -> bool:  # noqa: N802
        if event.type() == QEvent.Paint:
            self.seen.append("paint")
        return False


def _objects(window) -> list[int]:
    lst = window.objects_panel.list
    return [lst.item(r).data(Qt.UserRole) for r in range(lst.count())]


def test_on_d_the_canvas_paints_before_the_docks_rebuild(make_window, tmp_path, qtbot):
    labelled_frames(tmp_path / "img", boxes_in_frame=lambda i: 2 + i)
    window = make_window(tmp_path / "img")
    window.loader.settle()
    qtbot.wait(300)
    order = Order(window)
    key(window, Qt.Key_D)
    qtbot.waitUntil(lambda: "docks" in order.seen)
    qtbot.wait(100)
    assert order.seen[:2] == ["paint", "docks"], order.seen
    assert order.seen.count("docks") == 1
    assert _objects(window) == sorted(window.doc.ann.boxes) == [1, 2, 3]
    assert window.matrix_panel.model.ids == [1, 2, 3]
    assert window.relations_panel.model.ids == sorted(window.doc.ann.relations)


def test_a_key_queued_behind_d_acts_on_the_new_images_docks(make_window, tmp_path, qtbot):
    labelled_frames(tmp_path / "img", boxes_in_frame=lambda i: 2 + i)
    window = make_window(tmp_path / "img")
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    window.loader.settle()
    qtbot.wait(300)
    key(window, Qt.Key_D, widget=panel.view)
    # No event loop turn in between (a second key already queued): the matrix has the new
    # image's 3 boxes when the key reaches it.
    QTest.keyClick(panel.view, Qt.Key_Down)
    assert panel.model.ids == [1, 2, 3]
    assert _objects(window) == [1, 2, 3]
