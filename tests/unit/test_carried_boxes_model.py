"""Carried boxes are one plain state: an offer is pending until taken (accepted) or dropped,
observers hear every change, the relations are planned by the ids the boxes get in the
document, and the robot box follows its end effector only when both frames know it."""

import pytest

from labelimg_rel.carried_boxes import (
    CarriedBoxes,
    carried_rects,
    looks_like_sequence,
    plan_relations,
)
from labelimg_rel.effector import DEFAULT_ROBOT_LABEL
from labelimg_rel.model import ImageAnnotation

BOXES = (("red container", (10, 60, 40, 85)), ("orange container", (60, 60, 90, 85)),
         (DEFAULT_ROBOT_LABEL, (50, 5, 120, 40)))


def _frame(boxes=BOXES, name: str = "f.png") -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=160, height=90)
    for label, rect in boxes:
        ann.add_box(label, rect)
    return ann


def test_an_offer_is_pending_until_taken_or_dropped():
    model, calls = CarriedBoxes(), []
    model.observe(lambda: calls.append(model.pending))
    assert not model.pending and model.take() is None and not model.drop() and calls == []
    model.set_offer("a.png", list(BOXES), [1, 2, 3], [(1, "left of", 2)])
    assert model.pending and model.boxes == list(BOXES) and calls == [True]
    offer = model.take()
    assert offer is not None and offer.source == "a.png" and offer.relations == ((1, "left of", 2),)
    assert not model.pending and model.relations == [] and calls == [True, False]
    model.set_offer("a.png", list(BOXES), [1, 2, 3], [])
    assert model.drop() and not model.pending and calls[-1] is False


def test_an_offer_of_no_boxes_is_nothing_pending():
    model = CarriedBoxes()
    model.set_offer("a.png", [], [], [])
    assert not model.pending and model.offer is None


def test_every_box_needs_its_id():
    with pytest.raises(ValueError, match="3 carried boxes but 2 ids"):
        CarriedBoxes().set_offer("a.png", list(BOXES), [1, 2], [])


def test_replanning_keeps_the_boxes_and_replaces_the_relations():
    model = CarriedBoxes()
    model.replan([1], [])  # nothing offered: nothing to re-plan
    assert model.offer is None
    model.set_offer("a.png", list(BOXES), [4, 5, 6], [(4, "left of", 5)])
    model.replan([7, 8, 9], [(9, "above", 7)])
    assert model.boxes == list(BOXES) and model.relations == [(9, "above", 7)]
    assert model.offer.indexed_relations() == [(2, "above", 0)]  # what the preview draws


def test_relations_are_planned_by_the_ids_the_document_gives():
    current = _frame(boxes=(("cup", (130, 60, 150, 85)),))  # a box drawn meanwhile: id 1
    ids, relations = plan_relations(current, list(BOXES), None, None)
    added = [current.add_box(label, rect).id for label, rect in BOXES]
    assert ids == added == [2, 3, 4]
    assert relations and all(s in ids and o in ids for s, _p, o in relations)  # not the cup's
    assert (2, "left of", 3) in relations


def test_the_robot_box_follows_its_end_effector_only_when_both_frames_know_it():
    previous = _frame()
    assert carried_rects(previous, 160, 90) == list(BOXES)
    assert carried_rects(previous, 160, 90, there=(118.0, 38.0), here=None) == list(BOXES)
    moved = dict(carried_rects(previous, 160, 90, there=(118.0, 38.0), here=(128.0, 48.0)))
    assert moved["red container"] == BOXES[0][1]  # only the robot moves
    assert moved[DEFAULT_ROBOT_LABEL] != BOXES[2][1]
    assert moved[DEFAULT_ROBOT_LABEL][2:] == (130, 50)  # the edge at the end effector follows


def test_frame_folders_look_like_sequences_and_photo_folders_do_not():
    assert looks_like_sequence([f"{1_650_000_000_000_000_000 + i}.png" for i in range(5)])
    assert looks_like_sequence([f"frame_{i:04d}.jpg" for i in range(5)])
    assert not looks_like_sequence(["kitchen.png", "table.png"])
    assert not looks_like_sequence([])
