"""Every command that takes poses takes a ROS bag too: ``poses topics``, ``poses check``,
``export vg --poses`` and ``stats --poses``, with ``--topic``; a text file with bag options is
refused."""

import json

import numpy as np
import pytest

pytest.importorskip("rosbags")

from labelimg_rel.cli import main
from tests.conftest import make_image
from tests.unit.test_rosbag_poses import PERIOD, T0, N, bag_path, write_pose_bag


@pytest.fixture
def frames_and_bag(tmp_path):
    bag = bag_path(tmp_path, "ros1")
    stamps, xyz = write_pose_bag(bag, "ros1")
    images = tmp_path / "frames"
    picks = [10, 100, 250]
    for k in picks:
        make_image(images / f"{int(stamps[k])}.png", (64, 48))
    return images, bag, stamps, xyz, picks


def test_poses_topics_and_check_with_a_bag(frames_and_bag, capsys):
    images, bag, stamps, xyz, picks = frames_and_bag
    assert main(["poses", "topics", str(bag), "--json"]) == 0
    topics = {t["topic"]: t for t in json.loads(capsys.readouterr().out)}
    assert topics["/robot_pose"]["pose_capable"] and topics["/robot_pose"]["count"] == N
    assert main(["poses", "check", str(images), str(bag), "--topic", "/robot_pose",
                 "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["matched"] == 3
    for entry, k in zip(report["images"], picks, strict=True):
        assert entry["pose_stamp_ns"] == int(stamps[k])
        assert entry["position"] == pytest.approx(list(xyz[k]), abs=1e-12)


def test_export_and_stats_take_the_bag(frames_and_bag, tmp_path, capsys):
    images, bag, _stamps, xyz, picks = frames_and_bag
    out = tmp_path / "vg"
    assert main(["export", "vg", str(images), "-o", str(out), "--include-unlabelled",
                 "--poses", str(bag), "--topic", "/robot_pose"]) == 0
    data = json.loads((out / "image_data.json").read_text())
    got = np.array([[d["robot_position"][k] for k in "xyz"] for d in data])
    np.testing.assert_allclose(got, xyz[picks], atol=1e-12)
    capsys.readouterr()
    assert main(["stats", str(images), "--poses", str(bag), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["poses_matched"] == 3


def test_bag_options_on_a_text_file_and_a_missing_bag_are_refused(frames_and_bag, tmp_path,
                                                                  capsys):
    images, _bag, *_ = frames_and_bag
    text = tmp_path / "poses.csv"
    text.write_text(f"timestamp,x,y,z\n{T0},0,0,0\n{T0 + PERIOD},1,1,1\n")
    assert main(["poses", "check", str(images), str(text), "--topic", "/robot_pose"]) == 2
    assert "apply to ROS bags" in capsys.readouterr().err
    assert main(["poses", "check", str(images), str(tmp_path / "nope.bag")]) == 2
    assert "no such file or bag" in capsys.readouterr().err
