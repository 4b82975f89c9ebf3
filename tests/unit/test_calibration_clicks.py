"""Calibration clicks are one plain state: clicks in frames with a synced pose are kept (others
refused), the camera is refitted after every change and reprojects the demo's end effector
within a pixel, a wrong click is named an outlier, undo removes the latest click, and the clock
offset is estimated from the clicks."""

import os

import numpy as np
import pytest

from labelimg_rel.calibration_clicks import CalibrationClicks, spread_frames
from labelimg_rel.camera import CalibrationError
from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera, write_demo
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.pose_session import PoseSession


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    return write_demo(str(tmp_path_factory.mktemp("cal") / "d"), n=40, width=480, height=270)


def truth_px(name: str) -> tuple[float, float]:
    t = (int(name.split(".")[0]) - START_NS) / 1e9
    u, v = demo_camera(480, 270).project(np.array([_effector_xyz(t)]))[0]
    return float(u), float(v)


def _clicks(demo, poses_path: str | None = None) -> tuple[CalibrationClicks, PoseSession]:
    poses = PoseSession(interpolate=True)
    poses.set_images(sorted(os.listdir(demo["images"])))
    poses.set_track(load_poses(poses_path or demo["poses"]))
    return CalibrationClicks(poses), poses


def test_clicks_in_the_suggested_frames_fit_the_camera_and_name_the_wrong_one(demo):
    model, _poses = _clicks(demo)
    refits = []
    model.observe(lambda: refits.append(model.summary))
    frames = model.suggested()
    assert frames is not None and len(frames) == 8 and len(set(frames)) == 8
    for k, name in enumerate(frames):
        u, v = truth_px(name)
        assert model.add(name, u + (40 if k == 3 else 0), v)  # one click 40 px off
    assert len(refits) == 8 and refits[0] == "1 click(s); 6 or more are needed"
    assert model.result is not None and model.result.rms_px < 1.0
    assert model.fitted == frames  # image order
    assert not model.result.inliers[3] and model.verdict(3).endswith(" outlier")
    assert model.summary.startswith("7 of 8 clicks agree: RMS ")
    model.remove([frames[3]])
    assert len(model.clicks) == 7 and model.result.inliers.all()
    xyz = np.array([_effector_xyz((int(n.split(".")[0]) - START_NS) / 1e9) for n in frames])
    got = model.result.camera.project(xyz)
    want = np.array([truth_px(n) for n in frames])
    assert np.hypot(*(got - want).T).max() < 1.0


def test_undo_removes_the_latest_click_and_a_second_click_replaces_the_first(demo):
    model, poses = _clicks(demo)
    first, second = poses.names[0], poses.names[5]
    assert model.undo() is None  # nothing to undo
    model.add(first, 10, 10)
    model.add(second, 20, 20)
    model.add(first, 30, 30)  # again: replaces, and is now the latest
    assert model.clicks == {second: (20, 20), first: (30, 30)}
    assert model.undo() == first and list(model.clicks) == [second]
    model.clear()
    assert model.clicks == {} and model.result is None and model.fitted == []


def test_a_frame_without_a_synced_pose_takes_no_click(demo):
    model, _poses = _clicks(demo)
    assert not model.add("not-in-the-folder.jpg", 10, 10)
    assert not model.add(None, 10, 10)
    assert model.clicks == {}


def test_before_poses_are_synced_no_frames_are_suggested(demo):
    model = CalibrationClicks(PoseSession())
    assert model.suggested() is None
    assert model.offset_blocker() == "The offset needs a pose file and 6 or more clicks"
    with pytest.raises(CalibrationError, match="needs a pose file"):
        model.estimate_offset()


def test_the_clock_offset_is_estimated_from_the_clicks(demo, tmp_path):
    lines = open(demo["poses"]).read().splitlines()
    shifted = [lines[0]]
    for row in lines[1:]:  # the pose clock runs 40 ms ahead of the camera's
        cells = row.split(",")
        cells[2] = str(int(cells[2]) + 40_000_000)
        shifted.append(",".join(cells))
    path = tmp_path / "shifted.csv"
    path.write_text("\n".join(shifted) + "\n")
    model, poses = _clicks(demo, str(path))
    for name in poses.names[::3]:
        model.add(name, *truth_px(name))
    assert model.offset_blocker() is None
    assert abs(model.estimate_offset().offset_ms - 40.0) < 10.0


def test_spread_frames_picks_far_apart_positions_in_image_order():
    names = [f"{i}.png" for i in range(6)]
    xyz = np.array([[0, 0, 0], [0.01, 0, 0], [1, 0, 0], [np.nan, 0, 0], [0, 1, 0], [1, 1, 0]])
    picked = spread_frames(names, xyz, k=3)
    assert len(picked) == 3 and "3.png" not in picked  # no position: never suggested
    assert picked == sorted(picked, key=names.index)
    assert not {"0.png", "1.png"} <= set(picked)  # two frames at one place: one is enough
