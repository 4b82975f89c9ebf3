"""A robot box that does not hold the projected end effector is a ``pose_mismatch`` (the box, the
pose sync or the camera is wrong), in ``check --poses --camera`` and in the window's Issues dock;
boxes ``propagate`` could not match are ``carried_box`` until the frame is verified."""

import os

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.review import review

ROBOT = "robot manipulator"


def frame() -> ImageAnnotation:
    ann = ImageAnnotation(filename="a.jpg", width=640, height=480)
    ann.add_box("red container", (10, 300, 100, 380))
    ann.add_box(ROBOT, (300, 50, 500, 250))
    return ann


def test_review_finds_the_mismatch_only_outside_the_robot_box():
    labels = load_label_set()
    assert not [i for i in review(frame(), labels, effector=(400, 100)) if i.kind ==
                "pose_mismatch"]
    found = [i for i in review(frame(), labels, effector=(50, 50)) if i.kind == "pose_mismatch"]
    assert len(found) == 1 and found[0].box_ids == [2] and "(50, 50)" in found[0].message


def test_carried_boxes_are_issues_until_verified():
    ann = frame()
    ann.extra_xml.append('<propagated_from flagged_boxes="1">x.jpg</propagated_from>')
    kinds = [i.kind for i in review(ann, load_label_set())]
    assert kinds.count("carried_box") == 1
    ann.verified = True
    assert "carried_box" not in [i.kind for i in review(ann, load_label_set())]


def _moved_robot(demo_data) -> str:
    labels = demo_data["labels"]
    name = next(n for n in sorted(os.listdir(labels)) if n.endswith(".xml"))
    ann = read_voc(os.path.join(labels, name))
    robot = next(b for b in ann.boxes.values() if b.label == ROBOT)
    ann.set_box_rect(robot.id, (0, ann.height - 20, 20, ann.height))  # far from the arm
    write_voc(ann, os.path.join(labels, name))
    return name


def test_check_with_poses_and_camera(demo_data, capsys):
    args = ["check", demo_data["images"], "--save-dir", demo_data["labels"], "--poses",
            demo_data["poses"], "--camera", demo_data["camera"], "--interpolate"]
    # The demo holds one deliberate inverse conflict (exit 1 for it alone); its boxes hold the
    # effector, so no pose_mismatch is among the issues.
    assert main(args) == 1
    out = capsys.readouterr().out
    assert "pose_mismatch" not in out and "1 issue(s) in 1 of 5 annotated file(s)" in out
    name = _moved_robot(demo_data)
    assert main(args) == 1
    out = capsys.readouterr().out
    lines = [ln for ln in out.splitlines() if "pose_mismatch" in ln]
    assert len(lines) == 1 and name in lines[0]
    assert "2 issue(s) in 1 of 5 annotated file(s)" in out  # the same file as the conflict


def test_the_issues_dock_lists_it(make_window, demo_data):
    name = _moved_robot(demo_data)
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.open_image(name[:-4] + ".jpg")
    assert "pose_mismatch" in [i.kind for i in window.issues_panel.issues]
