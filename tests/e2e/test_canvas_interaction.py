"""Boxes on the canvas, driven with real mouse and key events."""

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import read_voc
from tests.conftest import make_image
from tests.gui_helpers import answer_next_dialog, box_centre, click, click_box, drag, key


def _labelled_window(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    return make_window(tmp_path / "img")


def _draw(window, start, end, label=None, keys=(Qt.Key_Return,)):
    seen = answer_next_dialog(label, keys)
    key(window, Qt.Key_W)
    drag(window, start, end)
    return seen


def test_draw_and_label_a_box(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    seen = _draw(window, (50, 60), (150, 160), "oran")  # type-ahead completes the class
    assert seen == ["Box label"]
    [box] = window.doc.ann.boxes.values()
    assert box.label == "orange container"
    assert abs(box.xmin - 50) <= 1 and abs(box.ymax - 160) <= 1
    assert all(isinstance(v, int) for v in box.rect)
    assert window.isWindowModified()
    # The last label is remembered: W, drag, Enter makes another of the same class.
    _draw(window, (200, 60), (300, 160))
    assert [b.label for b in window.doc.ann.boxes.values()] == ["orange container"] * 2
    # A number key picks the N-th class directly.
    _draw(window, (200, 200), (260, 260), keys=(Qt.Key_4,))
    assert window.doc.ann.boxes[3].label == "robot manipulator"


def test_new_label_typed_in_full_is_kept(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    _draw(window, (50, 60), (150, 160), "spoon")
    assert window.doc.ann.boxes[1].label == "spoon"
    assert "spoon" in window.labels.classes


def test_move_resize_nudge_and_undo(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    _draw(window, (50, 50), (150, 150), "red")
    click_box(window, 1)
    drag(window, box_centre(window, 1), (140, 120))
    box = window.doc.ann.boxes[1]
    assert abs(box.xmin - 90) <= 2 and abs(box.ymin - 70) <= 2
    # Resize by the bottom-right handle.
    drag(window, (box.xmax, box.ymax), (box.xmax + 40, box.ymax + 30))
    assert abs(box.width - 140) <= 2 and abs(box.height - 130) <= 2
    before = box.rect
    key(window, Qt.Key_Right)
    key(window, Qt.Key_Right)
    key(window, Qt.Key_Down, Qt.ShiftModifier)
    assert box.rect == (before[0] + 2, before[1] + 10, before[2] + 2, before[3] + 10)
    window.acts.undo.trigger()  # nudges merge into one step
    assert box.rect == before
    assert window.acts.undo.text().startswith("&Undo Resize box")


def test_delete_and_duplicate_box(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    _draw(window, (50, 50), (150, 150), "red")
    click_box(window, 1)
    key(window, Qt.Key_D, Qt.ControlModifier)
    assert len(window.doc.ann.boxes) == 2 and window.doc.ann.boxes[2].xmin == 60
    key(window, Qt.Key_Delete)
    assert list(window.doc.ann.boxes) == [1]
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert list(window.doc.ann.boxes) == [1, 2]


def test_relabel_by_double_click(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    _draw(window, (50, 50), (150, 150), "red")
    answer_next_dialog("yellow")
    from PyQt5.QtTest import QTest

    from tests.gui_helpers import to_view
    QTest.mouseDClick(window.view.viewport(), Qt.LeftButton, Qt.NoModifier,
                      to_view(window, 100, 100))
    assert window.doc.ann.boxes[1].label == "yellow container"


def test_zoom_and_fit(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    fitted = window.view.zoom()
    key(window, Qt.Key_Equal, Qt.ControlModifier)
    assert window.view.zoom() > fitted
    key(window, Qt.Key_F, Qt.ControlModifier)
    assert abs(window.view.zoom() - fitted) < 1e-6


def test_saved_boxes_match_the_canvas(make_window, tmp_path):
    window = _labelled_window(make_window, tmp_path)
    _draw(window, (50, 50), (150, 150), "red")
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = read_voc(tmp_path / "img" / "a.xml")
    assert saved.boxes == window.doc.ann.boxes
    assert not window.isWindowModified()
    click(window, 10, 10)


def test_hand_zoom_is_kept_across_images_and_fit_is_reapplied(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    fitted = window.view.zoom()
    key(window, Qt.Key_Equal, Qt.ControlModifier)
    zoomed = window.view.zoom()
    key(window, Qt.Key_D)
    assert window.view.zoom() == zoomed  # a hand-set zoom survives image changes
    key(window, Qt.Key_F, Qt.ControlModifier)
    window.resize(900, 700)
    QApplication.processEvents()
    assert window.view.zoom() < fitted  # fit mode follows the window size
