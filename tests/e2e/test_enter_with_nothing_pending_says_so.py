"""Enter on the canvas with no predictions, carried boxes or suggestions pending did nothing
and said nothing; the status bar now says nothing is pending and that G suggests. With
suggestions pending Enter still accepts them."""

from conftest import make_image
from gui_helpers import draw_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.gui.actions import NOTHING_TO_ACCEPT


def test_enter_with_nothing_pending_says_so(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    before = dict(window.doc.ann.relations)
    key(window, Qt.Key_Return)
    assert window.statusBar().currentMessage() == NOTHING_TO_ACCEPT
    assert window.doc.ann.relations == before and window.doc.undo_stack.count() == 0


def test_enter_after_g_still_accepts_the_suggestions(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    window = make_window(tmp_path / "img")
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    key(window, Qt.Key_G)
    pending = len(window.suggestions.triples())
    assert pending
    key(window, Qt.Key_Return)
    assert window.statusBar().currentMessage() == f"Accepted {pending} suggested relations"
    assert len(window.doc.ann.relations) == pending
