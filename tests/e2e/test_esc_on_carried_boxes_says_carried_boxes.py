"""Esc on boxes carried onto an unlabelled frame said 'Suggestions discarded' (there were no
suggestions); it now says 'Carried boxes discarded'. Esc on G's suggestions still says
'Suggestions discarded'."""

from conftest import make_image
from gui_helpers import draw_box, key
from PyQt5.QtCore import Qt

T0 = 1_650_000_000_000_000_000


def test_esc_on_carried_boxes_says_carried_boxes(make_window, tmp_path):
    names = [f"{T0 + i * 200_000_000}.png" for i in range(3)]  # a sequence: carrying is on
    for name in names:
        make_image(tmp_path / "img" / name, (400, 300))
    window = make_window(tmp_path / "img")
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    key(window, Qt.Key_S, Qt.ControlModifier)
    key(window, Qt.Key_D)
    assert window.current == names[1] and window.carried.pending
    key(window, Qt.Key_Escape)
    assert window.statusBar().currentMessage() == "Carried boxes discarded"
    assert not window.carried.pending and not window.doc.ann.boxes


def test_esc_on_suggestions_says_suggestions(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    window = make_window(tmp_path / "img")
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    key(window, Qt.Key_G)
    assert window.suggestions
    key(window, Qt.Key_Escape)
    assert window.statusBar().currentMessage() == "Suggestions discarded"
    assert not window.suggestions
