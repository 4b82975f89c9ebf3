"""Predicate plates and box labels never overlap: the pure layout, the demo frames, 90 arrows."""

import os

from PyQt5.QtCore import QRect
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.plate_layout import any_overlap, place_labels, place_plates
from labelimg_rel.gui.window_layout import default_window_size
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations
from tests.conftest import make_image

LAPTOP = QRect(0, 0, 1366, 768)


def test_crossing_and_opposite_arrows_get_separate_plates():
    # A->B and B->A side by side, and a third arrow crossing both at the middle.
    segments = [(0, 0, 100, 0), (100, 4, 0, 4), (50, -50, 50, 50)]
    placed = place_plates(segments, [(30, 10)] * 3)
    assert all(r is not None for r in placed)
    assert any_overlap(placed) is None
    # A->B's plate sits nearer its subject end (x = 0), B->A's nearer its own (x = 100).
    assert (placed[0][0] + placed[0][2]) / 2 < 50 < (placed[1][0] + placed[1][2]) / 2


def test_plates_avoid_labels_and_those_without_room_are_left_out():
    label = (0, -20, 100, 20)
    placed = place_plates([(0, 0, 100, 0)] * 40, [(30, 10)] * 40, [label],
                          bounds=(-60, -60, 160, 60))
    shown = [r for r in placed if r is not None]
    assert any_overlap([*shown, label]) is None
    assert 0 < len(shown) < 40  # some fit, the rest are counted as hidden


def test_box_labels_move_or_shorten_before_they_overlap():
    boxes = [(10, 30, 110, 130), (20, 35, 120, 135), (30, 40, 130, 140)]
    out = place_labels(boxes, [(90, 12)] * 3, [(20, 12)] * 3, bounds=(0, 0, 400, 400))
    shown = [r for r in out.rects if r is not None]
    assert len(shown) == 3 and any_overlap(shown) is None


def _open_default(make_window, image_dir, save_dir=None):
    window = make_window(image_dir, save_dir)
    window.resize(default_window_size(LAPTOP))  # the first size on a 1366x768 laptop
    QApplication.processEvents()
    window.view.fit_window()
    return window


def _check_frame(window) -> tuple[int, int]:
    report = window.scene.ensure_layout()
    rects = [(r.left(), r.top(), r.right(), r.bottom()) for r in report.all_rects()]
    assert any_overlap(rects) is None, window.current
    assert len(report.label_rects) + report.hidden_labels == len(window.doc.ann.boxes)
    n = len(window.doc.ann.relations)
    assert len(report.plate_rects) + report.hidden_plates == n
    assert "plate(s) shown" in report.summary()
    return len(report.plate_rects), report.hidden_plates


def test_every_demo_frame_at_the_default_size(make_window, tmp_path):
    from labelimg_rel.demo import write_demo

    demo = write_demo(str(tmp_path / "demo"), n=12)
    window = _open_default(make_window, demo["images"], demo["labels"])
    figures = {}
    for name in window.dataset.images:
        window.open_image(name)
        figures[name] = _check_frame(window)
    related = {k: v for k, v in figures.items() if sum(v) == 12}
    assert related, figures
    # A 3DRF-Pos frame: all 12 plates readable at the default size.
    assert all(hidden == 0 for _placed, hidden in related.values()), figures


def test_ten_boxes_with_ninety_relations(make_window, tmp_path):
    make_image(tmp_path / "img" / "ten.jpg", (1920, 1080), (150, 110, 70))
    ann = ImageAnnotation(filename="ten.jpg", width=1920, height=1080)
    labels = ["red container", "orange container", "yellow container", "robot manipulator"]
    for i in range(10):
        r, c = divmod(i, 4)
        x, y = 120 + c * 440 + (r % 2) * 150, 120 + r * 330
        ann.add_box(labels[i % 4], (x, y, x + 220, y + 170))
    for s, p, o in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(s, p, o)
    assert len(ann.relations) == 90
    write_voc(ann, os.path.join(tmp_path, "img", "ten.xml"))
    window = _open_default(make_window, tmp_path / "img")
    placed, hidden = _check_frame(window)
    assert placed >= 80, (placed, hidden)  # most readable at a glance, the rest on hover
    # Zoomed in, the plates are smaller in scene units: fewer are hidden, none overlap.
    window.view.zoom_by(2.0)
    more, fewer = _check_frame(window)
    assert fewer <= hidden


def test_the_status_bar_counts_the_hidden_plates(make_window, tmp_path):
    make_image(tmp_path / "img" / "ten.jpg", (1920, 1080), (150, 110, 70))
    ann = ImageAnnotation(filename="ten.jpg", width=1920, height=1080)
    for i in range(10):
        x = 40 + i * 185
        ann.add_box("red container", (x, 500, x + 150, 640))
    for s, p, o in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(s, p, o)
    write_voc(ann, os.path.join(tmp_path, "img", "ten.xml"))
    window = _open_default(make_window, tmp_path / "img")
    label = window.flow.plates_label
    _placed, hidden = _check_frame(window)
    assert hidden > 0  # ten boxes in a row: most arrows share the same strip
    assert label.isVisibleTo(window) and label.text() == f"{hidden} plates hidden"
    assert "hover an arrow" in label.toolTip()
    window.editor.delete_relations(list(window.doc.ann.relations))
    assert window.scene.ensure_layout().hidden_plates == 0
    assert not label.isVisibleTo(window)  # nothing hidden: nothing said
