"""With poses and a camera, ``suggest`` places the robot at its projected end effector: the demo's
boxes-only frames get exactly their true relations (from box centres alone they do not)."""

import os

import pytest

from labelimg_rel.cli import main
from labelimg_rel.demo import write_demo
from labelimg_rel.formats.voc import read_voc


@pytest.fixture
def demo60(tmp_path):
    """60 frames, 15 of them boxes only (the arm sweeps far from its box centre after 5 s)."""
    return write_demo(str(tmp_path / "d60"), n=60, width=480, height=270)


def _boxes_only(demo_data):
    labels = demo_data["labels"]
    return [n for n in sorted(os.listdir(labels)) if n.endswith(".xml")
            and not read_voc(os.path.join(labels, n)).relations]


def _keys(path):
    return {r.key for r in read_voc(path).relations.values()}


def test_suggest_with_the_camera_gives_the_true_robot_relations(demo60, capsys):
    demo_data = demo60
    frames = _boxes_only(demo_data)
    assert len(frames) == 15
    args = ["suggest", demo_data["images"], "--save-dir", demo_data["labels"], "--write",
            "--poses", demo_data["poses"], "--camera", demo_data["camera"], "--interpolate"]
    assert main(args) == 0
    for name in frames:
        assert _keys(os.path.join(demo_data["labels"], name)) == \
            _keys(os.path.join(demo_data["truth"], name))


def test_without_the_camera_some_robot_relations_differ(demo60):
    demo_data = demo60
    frames = _boxes_only(demo_data)
    assert main(["suggest", demo_data["images"], "--save-dir", demo_data["labels"],
                 "--write"]) == 0
    wrong = sum(_keys(os.path.join(demo_data["labels"], n)) !=
                _keys(os.path.join(demo_data["truth"], n)) for n in frames)
    assert wrong >= 1  # the box centre is not the end effector


def test_poses_without_camera_is_refused(demo_data, capsys):
    assert main(["suggest", demo_data["images"], "--poses", demo_data["poses"]]) == 2
    assert "go together" in capsys.readouterr().err
