"""A ROS 2 recording's metadata.yaml is taken wherever the recording's folder is: --poses (with
--topic), poses topics, poses check, export, and the window's pose loading."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest
from PIL import Image

pytest.importorskip("rosbags")

from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from labelimg_rel import cli
from labelimg_rel.cli import main
from labelimg_rel.formats.pose_sources import is_bag, load_pose_source

T0 = 1_650_000_000_000_000_000
PERIOD = 20_000_000


def write_ros2(folder) -> np.ndarray:
    """50 PoseStamped on /robot_pose and a String topic, written by rosbags' own writer."""
    ts = get_typestore(Stores.ROS2_HUMBLE)
    t = ts.types
    xyz = np.stack([np.linspace(0.1, 0.6, 50), np.zeros(50), np.full(50, 0.3)], axis=1)
    with Writer(folder, version=9, storage_plugin=StoragePlugin.SQLITE3) as w:
        pose_c = w.add_connection("/robot_pose", "geometry_msgs/msg/PoseStamped", typestore=ts)
        text_c = w.add_connection("/status", "std_msgs/msg/String", typestore=ts)
        for k in range(50):
            ns = T0 + k * PERIOD
            header = t["std_msgs/msg/Header"](
                stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                frame_id="base_link")
            pose = t["geometry_msgs/msg/Pose"](
                position=t["geometry_msgs/msg/Point"](x=xyz[k, 0], y=xyz[k, 1], z=xyz[k, 2]),
                orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
            msg = t["geometry_msgs/msg/PoseStamped"](header=header, pose=pose)
            w.write(pose_c, ns, ts.serialize_cdr(msg, msg.__msgtype__))
            if k % 10 == 0:
                text = t["std_msgs/msg/String"](data=f"step {k}")
                w.write(text_c, ns, ts.serialize_cdr(text, text.__msgtype__))
    return xyz


@pytest.fixture
def recording(tmp_path):
    bag = tmp_path / "run_ros2"
    xyz = write_ros2(bag)
    frames = tmp_path / "frames"
    frames.mkdir()
    for k in (5, 20, 35):
        Image.new("RGB", (64, 48)).save(frames / f"{T0 + k * PERIOD}.png")
    return bag, frames, xyz


def test_metadata_yaml_is_a_bag_for_poses_with_topic(recording):
    bag, _frames, xyz = recording
    meta = str(bag / "metadata.yaml")
    assert is_bag(meta)
    cli._check_window_poses(argparse.Namespace(poses=meta, topic="/robot_pose", frame=None))
    track = load_pose_source(meta, topic="/robot_pose")
    assert len(track) == 50 and np.allclose(track.xyz, xyz)


def test_poses_topics_and_check_take_metadata_yaml(recording, capsys):
    bag, frames, xyz = recording
    meta = str(bag / "metadata.yaml")
    assert main(["poses", "topics", meta, "--json"]) == 0
    topics = {t["topic"]: t for t in json.loads(capsys.readouterr().out)}
    assert topics["/robot_pose"]["pose_capable"] and topics["/robot_pose"]["count"] == 50
    assert main(["poses", "check", str(frames), meta, "--topic", "/robot_pose", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["matched"] == 3
    assert np.allclose(out["images"][1]["position"], xyz[20])


def test_export_takes_metadata_yaml_as_poses(recording, tmp_path, capsys):
    bag, frames, xyz = recording
    assert main(["export", "vg", str(frames), "-o", str(tmp_path / "vg"), "--include-unlabelled",
                 "--poses", str(bag / "metadata.yaml"), "--topic", "/robot_pose"]) == 0
    capsys.readouterr()
    data = json.loads((tmp_path / "vg" / "image_data.json").read_text())
    got = [[d["robot_position"][k] for k in "xyz"] for d in data]
    assert np.allclose(got, xyz[[5, 20, 35]])


def test_poses_topics_on_an_image_folder_says_it_is_no_recording(recording, capsys):
    _bag, frames, _xyz = recording
    assert main(["poses", "topics", str(frames)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "without metadata.yaml, so no ROS 2 recording" in err
    assert "Expected metadata" not in err
