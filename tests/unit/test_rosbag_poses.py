"""Robot poses read straight from real ROS 1 and ROS 2 bags written with rosbags' own writers:
exact stamps and positions against the generating trajectory, tf chains with static transforms,
the refusal that lists child frames, and bags that cannot be read."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rosbags")

from rosbags.rosbag1 import Writer as Writer1
from rosbags.rosbag2 import StoragePlugin
from rosbags.rosbag2 import Writer as Writer2
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from labelimg_rel.cli.bags import cmd_poses_topics
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.rosbag import ReadCancelled, list_topics, load_bag_poses
from labelimg_rel.sync import sync

T0 = 1_650_000_000_123_456_789
PERIOD = 20_000_000  # 50 Hz
LATENCY = 3_000_017  # record time = header stamp + this
N = 300
KINDS = ["ros1", "sqlite3", "mcap"]
BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def trajectory(i: np.ndarray) -> np.ndarray:
    return np.stack([0.5 + 0.2 * np.sin(i / 17.0), -0.1 + 0.05 * np.cos(i / 11.0),
                     0.3 + 1e-4 * i], axis=1)


class BagWriter:
    """One writer API over ROS 1 and ROS 2 (sqlite3, mcap) bags and their message classes."""

    def __init__(self, path: Path, kind: str) -> None:
        self.ros1 = kind == "ros1"
        self.ts = get_typestore(Stores.ROS1_NOETIC if self.ros1 else Stores.ROS2_HUMBLE)
        if self.ros1:  # Noetic's store has no tf2_msgs
            self.ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms",
                                                "tf2_msgs/msg/TFMessage"))
            self.writer = Writer1(path)
        else:
            plugin = StoragePlugin.MCAP if kind == "mcap" else StoragePlugin.SQLITE3
            self.writer = Writer2(path, version=9, storage_plugin=plugin)
        self.conns: dict[str, object] = {}

    def __enter__(self) -> BagWriter:
        self.writer.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.writer.close()

    def t(self, name: str):
        return self.ts.types[name]

    def header(self, ns: int, frame: str = "base_link"):
        stamp = self.t("builtin_interfaces/msg/Time")(sec=ns // 10**9, nanosec=ns % 10**9)
        extra = {"seq": 0} if self.ros1 else {}
        return self.t("std_msgs/msg/Header")(stamp=stamp, frame_id=frame, **extra)

    def write(self, topic: str, msg, record_ns: int) -> None:
        msgtype = msg.__msgtype__
        if topic not in self.conns:
            self.conns[topic] = self.writer.add_connection(topic, msgtype, typestore=self.ts)
        data = (self.ts.serialize_ros1 if self.ros1 else self.ts.serialize_cdr)(msg, msgtype)
        self.writer.write(self.conns[topic], record_ns, data)

    def pose(self, ns: int, xyz, frame: str = "base_link"):
        point = self.t("geometry_msgs/msg/Point")(x=xyz[0], y=xyz[1], z=xyz[2])
        quat = self.t("geometry_msgs/msg/Quaternion")(x=0.0, y=0.0, z=0.0, w=1.0)
        pose = self.t("geometry_msgs/msg/Pose")(position=point, orientation=quat)
        return self.t("geometry_msgs/msg/PoseStamped")(header=self.header(ns, frame), pose=pose)

    def transform(self, ns: int, parent: str, child: str, xyz, q):
        tr = self.t("geometry_msgs/msg/Transform")(
            translation=self.t("geometry_msgs/msg/Vector3")(x=xyz[0], y=xyz[1], z=xyz[2]),
            rotation=self.t("geometry_msgs/msg/Quaternion")(x=q[0], y=q[1], z=q[2], w=q[3]))
        return self.t("geometry_msgs/msg/TransformStamped")(header=self.header(ns, parent),
                                                             child_frame_id=child, transform=tr)

    def tf(self, *transforms):
        return self.t("tf2_msgs/msg/TFMessage")(transforms=list(transforms))


def bag_path(tmp_path: Path, kind: str, name: str = "run") -> Path:
    return tmp_path / (f"{name}.bag" if kind == "ros1" else name)


def write_pose_bag(path: Path, kind: str, frame: str = "base_link", status: bool = True
                   ) -> tuple[np.ndarray, np.ndarray]:
    """N PoseStamped at 50 Hz (plus a second, non-pose topic); returns (stamps, xyz)."""
    i = np.arange(N)
    stamps = T0 + i * PERIOD + i * 7  # odd nanoseconds: a float64 of seconds would lose them
    xyz = trajectory(i)
    with BagWriter(path, kind) as w:
        for k in range(N):
            w.write("/robot_pose", w.pose(int(stamps[k]), xyz[k], frame),
                    int(stamps[k]) + LATENCY)
            if status and k % 10 == 0:
                w.write("/status", w.t("std_msgs/msg/String")(data=f"step {k}"),
                        int(stamps[k]) + LATENCY)
    return stamps, xyz


# A static transform with a real rotation about a skew axis, and an offset.
STATIC_Q = tuple(float(v) for v in np.array([0.1, 0.2, 0.5, 0.8]) / math.sqrt(0.94))
STATIC_T = (1.5, -2.0, 0.25)


def rotation_matrix(q) -> np.ndarray:
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def arm_q(k: int) -> tuple[float, float, float, float]:
    a = 0.01 * k
    return (0.0, math.sin(a / 2), 0.0, math.cos(a / 2))


def write_tf_bag(path: Path, kind: str, static_on_tf: bool = False) -> tuple[np.ndarray,
                                                                           np.ndarray]:
    """world -> base_link fixed (on /tf_static, or re-sent on /tf in transforms[0] as some
    drivers do), base_link -> tool0 the arm at 50 Hz; returns (stamps, tool0 xyz in base_link)."""
    i = np.arange(N)
    stamps = T0 + i * PERIOD
    arm = trajectory(i)
    with BagWriter(path, kind) as w:
        if not static_on_tf:
            w.write("/tf_static", w.tf(w.transform(T0 - 10**9, "world", "base_link", STATIC_T,
                                                   STATIC_Q)), T0)
        for k in range(N):
            ns = int(stamps[k])
            arm_tr = w.transform(ns, "base_link", "tool0", arm[k], arm_q(k))
            if static_on_tf:
                fixed = w.transform(ns, "world", "/base_link", STATIC_T, STATIC_Q)
                w.write("/tf", w.tf(fixed, arm_tr), ns + LATENCY)
            else:
                w.write("/tf", w.tf(arm_tr), ns + LATENCY)
    return stamps, arm


@pytest.mark.parametrize("kind", KINDS)
def test_pose_stamped_exact(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    stamps, xyz = write_pose_bag(path, kind, frame="/base_link")
    track = load_bag_poses(path, topic="/robot_pose")
    assert track.stamps_ns.dtype == np.int64 and track.xyz.dtype == np.float64
    assert np.array_equal(track.stamps_ns, stamps)
    assert np.array_equal(track.xyz, xyz)  # bit for bit
    assert track.layout == "rosbag PoseStamped" and track.frame_id == "base_link"
    assert track.source == str(path) and "header.stamp" in track.stamp_source
    assert track.report.rows == N and track.report.duplicates == 0
    # the only pose topic is found without --topic; the record time on request
    assert np.array_equal(load_bag_poses(path).stamps_ns, stamps)
    rec = load_bag_poses(path, stamp="record")
    assert np.array_equal(rec.stamps_ns, stamps + LATENCY) and "record" in rec.stamp_source
    # synced images get the exact trajectory positions
    res = sync(stamps[::25] + 4_000_000, track)
    assert res.matched.all() and np.array_equal(res.xyz, xyz[::25])


def test_evenly_spaced_records_read_the_same(tmp_path):
    """Only poses in the chunks: the records are evenly spaced and read as one strided view."""
    path = bag_path(tmp_path, "ros1")
    stamps, xyz = write_pose_bag(path, "ros1", status=False)
    track = load_bag_poses(path)
    assert np.array_equal(track.stamps_ns, stamps) and np.array_equal(track.xyz, xyz)
    assert track.frame_id == "base_link"


@pytest.mark.parametrize("kind", KINDS)
def test_two_interleaved_pose_topics_each_read_whole(tmp_path, kind):
    """Two publishers alternate, so each topic's records are evenly spaced, and the last one
    of the second topic ends its chunk less than a stride from the end."""
    path = bag_path(tmp_path, kind)
    stamps = T0 + np.arange(50, dtype=np.int64) * 20_000_000
    arm = trajectory(np.arange(50))
    with BagWriter(path, kind) as w:
        for ns, xyz in zip(stamps.tolist(), arm, strict=True):
            w.write("/arm_pose", w.pose(ns, xyz), ns)
            w.write("/camera_pose", w.pose(ns, (9.0, 8.0, 7.0)), ns)
    for topic, want in (("/arm_pose", arm), ("/camera_pose", np.tile([9.0, 8.0, 7.0], (50, 1)))):
        track = load_bag_poses(path, topic=topic)
        assert np.array_equal(track.stamps_ns, stamps) and np.array_equal(track.xyz, want)


@pytest.mark.parametrize("kind", KINDS)
def test_list_topics(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    write_pose_bag(path, kind)
    topics = {t.topic: t for t in list_topics(path)}
    assert topics["/robot_pose"].count == N and topics["/robot_pose"].pose_capable
    assert topics["/robot_pose"].msgtype == "geometry_msgs/msg/PoseStamped"
    assert topics["/status"].count == N // 10 and not topics["/status"].pose_capable


def test_poses_topics_cli(tmp_path, capsys):
    path = bag_path(tmp_path, "ros1")
    write_pose_bag(path, "ros1")
    assert cmd_poses_topics([str(path)]) == 0
    out = capsys.readouterr().out
    assert "/robot_pose" in out and "geometry_msgs/msg/PoseStamped" in out and "300" in out
    assert cmd_poses_topics([str(path), "--json"]) == 0
    rows = {r["topic"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["/robot_pose"]["pose_capable"] and rows["/status"]["count"] == 30
    assert cmd_poses_topics([str(tmp_path / "missing.bag")]) == 2
    assert "missing.bag" in capsys.readouterr().err


@pytest.mark.parametrize("kind", KINDS)
def test_tf_chain_with_static_transform(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    stamps, arm = write_tf_bag(path, kind)
    track = load_bag_poses(path, topic="/tf", frame="tool0")  # default reference: the root
    expected = np.array(STATIC_T) + arm @ rotation_matrix(STATIC_Q).T
    assert np.array_equal(track.stamps_ns, stamps)
    np.testing.assert_allclose(track.xyz, expected, rtol=0, atol=1e-12)
    assert track.frame_id == "world" and track.layout == "rosbag tf"
    assert "/tf_static" in track.stamp_source
    rel = load_bag_poses(path, topic="/tf", frame="tool0", relative_to="base_link")
    assert np.array_equal(rel.xyz, arm) and rel.frame_id == "base_link"
    # the other way round: base_link's origin seen from the tool
    inv = load_bag_poses(path, topic="/tf", frame="base_link", relative_to="tool0")
    want = np.stack([-rotation_matrix(arm_q(k)).T @ arm[k] for k in range(N)])
    np.testing.assert_allclose(inv.xyz, want, rtol=0, atol=1e-12)


@pytest.mark.parametrize("kind", ["ros1", "mcap"])
def test_fixed_transform_first_on_tf_is_not_taken(tmp_path, kind):
    """The reported bug: transforms[0] = world -> base_link (fixed), transforms[1] the arm."""
    path = bag_path(tmp_path, kind)
    stamps, arm = write_tf_bag(path, kind, static_on_tf=True)
    with pytest.raises(AnnotationFileError) as err:
        load_bag_poses(path, topic="/tf")
    reason = err.value.reason
    assert "2 child frames" in reason and f"base_link ({N})" in reason
    assert f"tool0 ({N})" in reason and "--frame" in reason and "\n" not in reason
    track = load_bag_poses(path, frame="tool0")  # /tf is the only tf topic
    expected = np.array(STATIC_T) + arm @ rotation_matrix(STATIC_Q).T
    assert np.array_equal(track.stamps_ns, stamps)
    np.testing.assert_allclose(track.xyz, expected, rtol=0, atol=1e-12)


def test_child_frames_listed_with_static_ones(tmp_path):
    path = bag_path(tmp_path, "ros1")
    write_tf_bag(path, "ros1")
    with pytest.raises(AnnotationFileError) as err:
        load_bag_poses(path, topic="/tf")
    assert f"tool0 ({N})" in err.value.reason and "base_link (1 static)" in err.value.reason


def test_tf_refusals(tmp_path):
    path = bag_path(tmp_path, "ros1")
    write_tf_bag(path, "ros1")
    for kwargs, words in [({"frame": "gripper"}, ["'gripper' is not in the tf tree", "tool0"]),
                          ({"frame": "tool0", "relative_to": "map"}, ["'map'"]),
                          ({"frame": "base_link"}, ["static transforms only"])]:
        with pytest.raises(AnnotationFileError) as err:
            load_bag_poses(path, topic="/tf", **kwargs)
        assert all(w in err.value.reason for w in words), err.value.reason
    with pytest.raises(AnnotationFileError, match="no topic /pose"):
        load_bag_poses(path, topic="/pose")


@pytest.mark.parametrize("kind", ["ros1", "sqlite3"])
def test_transform_stamped_topic_and_struct_decoder(tmp_path, kind):
    from labelimg_rel.formats.rosbag_tf import decode_transforms

    path = bag_path(tmp_path, kind)
    with BagWriter(path, kind) as w:
        w.write("/tf_static", w.tf(w.transform(T0, "world", "base_link", STATIC_T, STATIC_Q)),
                T0)
        for k in range(20):
            msg = w.transform(T0 + k * PERIOD, "base_link", "tool0_long_name", trajectory(
                np.array([k]))[0], arm_q(k))
            w.write("/arm_pose", msg, T0 + k * PERIOD)
            tf = w.tf(msg, w.transform(T0, "a", "bc", (1.0, 2.0, 3.0), arm_q(k)))
            ser = (w.ts.serialize_ros1 if w.ros1 else w.ts.serialize_cdr)
            fast = decode_transforms(ser(tf, tf.__msgtype__), w.ros1, False, {})
            assert fast is not None and fast[0][:3] == ("base_link", "tool0_long_name",
                                                         T0 + k * PERIOD)
            assert fast[1][3] == (1.0, 2.0, 3.0, *arm_q(k))
            one = decode_transforms(ser(msg, msg.__msgtype__), w.ros1, True, {})
            assert one == fast[:1]
    track = load_bag_poses(path, topic="/arm_pose")  # one child frame: no --frame needed
    assert track.layout == "rosbag TransformStamped" and track.frame_id == "world"
    expected = np.array(STATIC_T) + trajectory(np.arange(20)) @ rotation_matrix(STATIC_Q).T
    np.testing.assert_allclose(track.xyz, expected, rtol=0, atol=1e-12)


def test_two_moving_edges_interpolate(tmp_path):
    """A mobile base at 10 Hz under an arm at 50 Hz: the base is interpolated at the arm's
    stamps, and arm stamps after the last base sample are dropped (no extrapolation)."""
    path = bag_path(tmp_path, "ros1")
    q = (0.0, 0.0, 0.0, 1.0)
    with BagWriter(path, "ros1") as w:
        for k in range(N):
            ns = T0 + k * PERIOD
            msgs = [w.transform(ns, "base_link", "tool0", (0.1 * k, 0.0, 1.0), q)]
            if k % 5 == 0:
                msgs.append(w.transform(ns, "odom", "base_link", (2.0 + 0.5 * k, 1.0, 0.0), q))
            w.write("/tf", w.tf(*msgs), ns)
    track = load_bag_poses(path, frame="tool0", relative_to="odom")
    last_base = (N - 1) // 5 * 5
    k = np.arange(last_base + 1)
    assert np.array_equal(track.stamps_ns, T0 + k * PERIOD)
    want = np.stack([2.0 + 0.5 * k + 0.1 * k, np.ones_like(k) * 1.0, np.ones_like(k) * 1.0],
                    axis=1)
    np.testing.assert_allclose(track.xyz, want, rtol=0, atol=1e-12)
    assert track.report.outside_window == N - 1 - last_base


def test_progress_and_cancel(tmp_path):
    path = bag_path(tmp_path, "sqlite3")
    write_pose_bag(path, "sqlite3")
    calls = []
    load_bag_poses(path, progress=lambda d, t: calls.append((d, t)) or True)
    assert calls[-1] == (N, N)
    with pytest.raises(ReadCancelled):
        load_bag_poses(path, progress=lambda d, t: False)


@pytest.mark.parametrize("kind", KINDS)
def test_corrupt_bags_one_line(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    write_pose_bag(path, kind)
    if kind == "ros1":
        data = path.read_bytes()
        path.write_bytes(data[:len(data) // 2])
    else:
        store = next(p for p in path.iterdir() if p.suffix in (".db3", ".mcap"))
        data = store.read_bytes()
        store.write_bytes(data[:len(data) // 3])
    with pytest.raises(AnnotationFileError) as err:
        load_bag_poses(path)
    assert err.value.path == str(path) and "\n" not in str(err.value)
    junk = tmp_path / "junk.bag"
    junk.write_bytes(b"not a bag at all\n" * 10)
    with pytest.raises(AnnotationFileError, match="not a ROS bag"):
        list_topics(junk)


def test_no_rosbags_gives_the_extra(monkeypatch, tmp_path):
    import labelimg_rel.formats.rosbag_io as io_mod

    monkeypatch.setattr(io_mod, "rosbags_modules", lambda: {})
    with pytest.raises(AnnotationFileError, match=r"pip install 'labelimg-rel\[ros\]'"):
        load_bag_poses(tmp_path / "x.bag")


def test_odometry_and_headerless_pose(tmp_path):
    path = bag_path(tmp_path, "ros1")
    with BagWriter(path, "ros1") as w:
        for k in range(10):
            ns = T0 + k * PERIOD
            ps = w.pose(ns, (k, 2 * k, 3 * k), "odom")
            odo = w.t("nav_msgs/msg/Odometry")(
                header=w.header(ns, "odom"), child_frame_id="base_link",
                pose=w.t("geometry_msgs/msg/PoseWithCovariance")(pose=ps.pose,
                                                                covariance=np.zeros(36)),
                twist=w.t("geometry_msgs/msg/TwistWithCovariance")(
                    twist=w.t("geometry_msgs/msg/Twist")(
                        linear=w.t("geometry_msgs/msg/Vector3")(x=9.0, y=9.0, z=9.0),
                        angular=w.t("geometry_msgs/msg/Vector3")(x=0.0, y=0.0, z=0.0)),
                    covariance=np.zeros(36)))
            w.write("/odom", odo, ns + LATENCY)
            w.write("/bare_pose", ps.pose, ns + LATENCY)
    odom = load_bag_poses(path, topic="/odom")
    assert odom.layout == "rosbag Odometry" and odom.frame_id == "odom"
    assert np.array_equal(odom.xyz[:, 1], 2.0 * np.arange(10))
    bare = load_bag_poses(path, topic="/bare_pose")
    assert np.array_equal(bare.stamps_ns, T0 + np.arange(10) * PERIOD + LATENCY)
    assert "record time" in bare.stamp_source and "no header" in bare.report.summary()
    with pytest.raises(AnnotationFileError, match="several pose topics"):
        load_bag_poses(path)


def test_benchmark_smoke(tmp_path):
    out = subprocess.run([sys.executable, str(BENCH / "bench_bags.py"), "--messages", "3000",
                          "--frames", "20", "--dir", str(tmp_path)], capture_output=True,
                         text=True, check=True, timeout=120).stdout
    row = json.loads(out.strip().splitlines()[-1])
    assert row["poses"] == 3000 and row["frames"] == 20 and row["poses_per_s"] > 0
