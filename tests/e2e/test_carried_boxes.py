"""Carried boxes in the window: the robot box stays on the arm, the relations Space would add are
drawn (as pending arrows) before Space, and Space verifies only what was on screen."""

import os

from gui_helpers import key, on_screen
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import read_voc

ROBOT = "robot manipulator"


def _onto_unlabelled_frame(make_window, demo_data):
    """Frame 2 (boxes only) -> D -> frame 3 (no file): its boxes and relations are offered."""
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.open_image(window.dataset.images[2])
    key(window, Qt.Key_D)
    assert window.carry.pending
    return window


def _truth(demo_data, name: str):
    return read_voc(os.path.join(demo_data["truth"], name[:-4] + ".xml"))


def test_carried_relations_are_drawn_before_space_and_space_adds_only_those(make_window,
                                                                            demo_data):
    window = _onto_unlabelled_frame(make_window, demo_data)
    name, carry = window.current, window.carry
    shown = carry.preview.shown_relations()
    assert len(shown) == 12 == len(window.carried.relations)
    # On the screen: every pending plate is painted, green, where the layout put it.
    pixels = on_screen(window.view.viewport())
    for arrow in carry.preview.arrows:
        r = window.view.mapFromScene(arrow.placed).boundingRect().adjusted(3, 3, -3, -3)
        plate = pixels[r.top():r.bottom(), r.left():r.right()].reshape(-1, 3).astype(int)
        green = (plate[:, 1] > plate[:, 0] + 40) & (plate[:, 1] > plate[:, 2] + 30)
        assert green.mean() > 0.4, f"plate of {arrow.tag.text()} not on screen"
    boxes = [label for label, _rect in carry.boxes]
    seen = {(boxes[s], p, boxes[o]) for s, p, o in shown}
    key(window, Qt.Key_Space)
    assert window.current != name  # accepted, verified, next frame
    window.open_image(name)
    ann = window.doc.ann
    assert ann.verified
    assert {(ann.boxes[r.subject_id].label, r.predicate, ann.boxes[r.object_id].label)
            for r in ann.relations.values()} == seen
    assert {r.key for r in ann.relations.values()} == \
        {r.key for r in _truth(demo_data, name).relations.values()}


def test_the_carried_robot_box_stays_on_the_arm(make_window, demo_data):
    window = _onto_unlabelled_frame(make_window, demo_data)
    carried = dict(window.carry.boxes)[ROBOT]
    truth = next(b.rect for b in _truth(demo_data, window.current).boxes.values()
                 if b.label == ROBOT)
    off = max(abs(a - b) for a, b in zip(carried, truth, strict=True))
    assert off <= 2, f"carried robot box {carried} is {off} px off the arm {truth}"
    drawn = window.carry.preview.box_rects()[[lab for lab, _r in window.carry.boxes].index(ROBOT)]
    assert (drawn.left(), drawn.top(), drawn.right(), drawn.bottom()) == carried


def test_space_does_not_verify_carried_boxes_that_are_off_screen(make_window, demo_data):
    window = _onto_unlabelled_frame(make_window, demo_data)
    name = window.current
    window.view.zoom_by(4.0)  # most of the frame is out of view
    key(window, Qt.Key_Space)
    assert window.current == name and not window.carry.pending
    assert len(window.doc.ann.boxes) == 4 and len(window.doc.ann.relations) == 12
    assert not window.doc.ann.verified
    assert "not verified" in window.statusBar().currentMessage()
    assert "outside the view" in window.statusBar().currentMessage()
    window.view.fit_window()
    key(window, Qt.Key_Space)  # now seen: Space toggles verified as usual
    assert window.doc.ann.verified


def test_space_does_not_verify_carried_predicates_that_found_no_room(make_window, demo_data):
    window = _onto_unlabelled_frame(make_window, demo_data)
    name = window.current
    window.view.zoom_by(0.2)  # every box in view, but the plates are wider than the frame
    assert len(window.carry.preview.shown_relations()) < 12
    key(window, Qt.Key_Space)
    assert window.current == name and not window.doc.ann.verified
    assert len(window.doc.ann.relations) == 12
    assert "had no room" in window.statusBar().currentMessage()
