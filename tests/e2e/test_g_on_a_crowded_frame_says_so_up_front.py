"""G on a frame with more pairs than the window draws says so at once and names the command
that relates it (300 boxes used to hang the window for minutes in G + Enter)."""

from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.limits import WINDOW_MAX_SUGGESTIONS
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image


def _crowded(folder, n: int) -> None:
    make_image(folder / "a.png", (1920, 1080))
    ann = ImageAnnotation(filename="a.png", width=1920, height=1080)
    for k in range(n):
        x, y = 20 + (k % 25) * 75, 20 + (k // 25) * 80
        ann.add_box("red container", (x, y, x + 60, y + 50))
    write_voc(ann, str(folder / "a.xml"))


def test_g_on_300_boxes_says_up_front_it_will_not_draw_them(make_window, tmp_path):
    _crowded(tmp_path / "img", 300)
    window = make_window(tmp_path / "img")
    window.view.setFocus()
    key(window, Qt.Key_G)
    message = window.statusBar().currentMessage()
    assert "89,700" in message and "labelimg-rel suggest" in message
    assert len(window.editor.suggestions) == 0
    key(window, Qt.Key_Return)  # nothing pending: nothing is added
    assert not window.doc.ann.relations and not window.doc.is_dirty()


def test_g_still_suggests_up_to_the_window_limit(make_window, tmp_path):
    n = 8
    assert n * (n - 1) <= WINDOW_MAX_SUGGESTIONS
    _crowded(tmp_path / "img", n)
    window = make_window(tmp_path / "img")
    window.view.setFocus()
    key(window, Qt.Key_G)
    assert len(window.editor.suggestions) == n * (n - 1)
