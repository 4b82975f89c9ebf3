"""Propagated robot boxes stay on the arm: the edge at the end effector follows it, the base's
edge stays (moving the whole box by the end effector's displacement left it 30-46 px off the
demo's arm at 1920x1080)."""

import glob
import os

from labelimg_rel.cli import main
from labelimg_rel.demo import write_demo
from labelimg_rel.effector import follow_effector
from labelimg_rel.formats.voc import read_voc

ROBOT = "robot manipulator"


def _robot(path: str) -> tuple[int, int, int, int]:
    return next(b.rect for b in read_voc(path).boxes.values() if b.label == ROBOT)


def test_propagated_robot_boxes_stay_on_the_arm(tmp_path, capsys):
    demo = write_demo(str(tmp_path / "d"), n=8, width=960, height=540)
    labelled = set(os.listdir(demo["labels"]))
    assert main(["propagate", demo["images"], "--save-dir", demo["labels"], "--poses",
                 demo["poses"], "--camera", demo["camera"], "--interpolate"]) == 0
    filled = sorted(set(os.listdir(demo["labels"])) - labelled - {".labelimg-rel"})
    assert len(filled) == 2  # frames 3 and 7
    for name in filled:
        carried = _robot(os.path.join(demo["labels"], name))
        truth = _robot(os.path.join(demo["truth"], name))
        off = max(abs(a - b) for a, b in zip(carried, truth, strict=True))
        assert off <= 2, f"{name}: robot box {carried} is {off} px off the arm {truth}"
    assert len(glob.glob(os.path.join(demo["truth"], "*.xml"))) == 8


def test_a_box_around_the_gripper_alone_moves_whole():
    rect = (100, 100, 180, 220)  # the end effector well inside on both axes
    assert follow_effector(rect, (140, 130), (150, 120), 640, 360) == (110, 90, 190, 210)
    # and it stays inside the image
    assert follow_effector(rect, (140, 130), (600, 120), 640, 360) == (560, 90, 640, 210)


def test_an_arm_box_keeps_its_base_edge():
    rect = (400, 20, 900, 300)  # base at the top right, end effector at the bottom left
    assert follow_effector(rect, (410, 290), (380, 320), 960, 540) == (370, 20, 900, 330)
