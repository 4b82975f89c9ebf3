"""Predictions on an unlabelled frame are pending: thresholds filter them, Del rejects the one
under the pointer, a click accepts one, Enter accepts what is shown as one undo step, and the
saved file holds exactly the accepted boxes (in frame pixels) and relations."""

from __future__ import annotations

import json

from conftest import make_image
from gui_helpers import click, key, to_view
from PyQt5.QtCore import QEvent, QPointF, Qt
from PyQt5.QtGui import QMouseEvent
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import read_voc
from labelimg_rel.gui.canvas.predicted_items import PredictedBoxItem, PredictedRelationItem

W, H = 640, 480
IW, IH = 800, 600  # SGB's test input for 640x480: shorter side 600
CLASSES = ["__background__", "red container", "orange container", "yellow container",
           "robot manipulator"]
PREDICATES = ["__background__", "left of", "right of", "above", "below"]
# label index, frame box, score
BOXES = [(1, (40, 300, 160, 400), 0.9), (4, (300, 60, 560, 420), 0.8),
         (2, (200, 320, 260, 380), 0.3), (3, (60, 40, 150, 120), 0.6)]
# subject, object, predicate index, score
RELS = [(0, 1, 1, 0.7), (1, 0, 2, 0.6), (3, 0, 3, 0.1)]


def write_sgb(folder):
    pred = {"0": {"bbox": [[x1 * IW / W, y1 * IH / H, x2 * IW / W, y2 * IH / H]
                           for _l, (x1, y1, x2, y2), _s in BOXES],
                  "bbox_labels": [lab for lab, _b, _s in BOXES],
                  "bbox_scores": [s for _l, _b, s in BOXES],
                  "rel_pairs": [[s, o] for s, o, _p, _sc in RELS],
                  "rel_labels": [p for _s, _o, p, _sc in RELS],
                  "rel_scores": [sc for _s, _o, _p, sc in RELS],
                  "rel_all_scores": [[0.0] + [sc if q == p else 0.01 for q in range(1, 5)]
                                     for _s, _o, p, sc in RELS]}}
    (folder / "custom_prediction.json").write_text(json.dumps(pred))
    (folder / "custom_data_info.json").write_text(json.dumps(
        {"idx_to_files": [str(folder / "images" / "a.jpg")], "ind_to_classes": CLASSES,
         "ind_to_predicates": PREDICATES}))
    return str(folder / "custom_prediction.json")


def pending(window):
    items = window.predictions.items
    return (sorted(i.index for i in items if isinstance(i, PredictedBoxItem)),
            sorted(i.index for i in items if isinstance(i, PredictedRelationItem)))


def hover(window, x, y):
    QApplication.sendEvent(window.view.viewport(), QMouseEvent(
        QEvent.MouseMove, QPointF(to_view(window, x, y)), Qt.NoButton, Qt.NoButton,
        Qt.NoModifier))


def test_pending_predictions_filter_reject_accept_undo_and_save(make_window, tmp_path):
    make_image(tmp_path / "images" / "a.jpg", (W, H))
    window = make_window(tmp_path / "images")
    assert window.predictions.load(write_sgb(tmp_path))
    assert window.predictions_dock.isVisible()
    assert pending(window) == ([0, 1, 3], [0, 1])  # boxes >= 0.50, relations >= 0.20
    window.predictions.box_slider.setValue(25)
    window.predictions.rel_slider.setValue(5)
    assert pending(window) == ([0, 1, 2, 3], [0, 1, 2])
    window.predictions.box_slider.setValue(50)
    window.predictions.rel_slider.setValue(20)
    assert pending(window) == ([0, 1, 3], [0, 1])
    # Del rejects the one under the pointer (the yellow container)
    hover(window, 100, 60)
    key(window, Qt.Key_Delete)
    assert pending(window) == ([0, 1], [0, 1])
    assert window.doc.ann.boxes == {}
    # a click accepts one: the robot
    click(window, 430, 100)
    assert [b.label for b in window.doc.ann.boxes.values()] == ["robot manipulator"]
    assert pending(window) == ([0], [0, 1])
    steps = window.doc.undo_stack.count()
    key(window, Qt.Key_Return)  # the rest that is shown: the red container, two relations
    ann = window.doc.ann
    assert sorted(b.label for b in ann.boxes.values()) == ["red container",
                                                           "robot manipulator"]
    assert sorted(r.predicate for r in ann.relations.values()) == ["left of", "right of"]
    assert window.doc.undo_stack.count() == steps + 1 and pending(window) == ([], [])
    key(window, Qt.Key_Z, Qt.ControlModifier)  # one step back: robot only, the rest pending
    assert len(window.doc.ann.boxes) == 1 and not window.doc.ann.relations
    assert pending(window) == ([0], [0, 1])
    key(window, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert len(window.doc.ann.relations) == 2 and pending(window) == ([], [])
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = read_voc(tmp_path / "images" / "a.xml")
    by_label = {b.label: b.rect for b in saved.boxes.values()}
    for lab, rect, _s in BOXES[:2]:
        got = by_label[CLASSES[lab]]
        assert max(abs(g - t) for g, t in zip(got, rect, strict=True)) <= 1, (got, rect)
    names = {b.id: b.label for b in saved.boxes.values()}
    assert sorted((names[r.subject_id], r.predicate, names[r.object_id])
                  for r in saved.relations.values()) == [
        ("red container", "left of", "robot manipulator"),
        ("robot manipulator", "right of", "red container")]


def test_esc_rejects_all_pending_predictions_and_nothing_is_written(make_window, tmp_path):
    make_image(tmp_path / "images" / "a.jpg", (W, H))
    window = make_window(tmp_path / "images")
    window.predictions.load(write_sgb(tmp_path))
    key(window, Qt.Key_Escape)
    assert pending(window) == ([], [])
    key(window, Qt.Key_Return)
    assert window.doc.ann.boxes == {} and not window.doc.is_dirty()
    assert not (tmp_path / "images" / "a.xml").exists()


def test_opening_another_folder_drops_the_predictions(make_window, tmp_path):
    make_image(tmp_path / "images" / "a.jpg", (W, H))
    make_image(tmp_path / "other" / "a.jpg", (W, H))  # same name, another frame
    window = make_window(tmp_path / "images")
    window.predictions.load(write_sgb(tmp_path))
    assert pending(window)[0]
    window.open_dir(str(tmp_path / "other"))
    assert window.current == "a.jpg" and pending(window) == ([], [])
    assert window.predictions.preds is None
