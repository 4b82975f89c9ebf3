"""One interpolation rule everywhere (labelimg_rel.sync): blend the two poses that bracket the
image time when they are at most --max-gap-ms apart (default: 3 median pose periods), in the
window's pose session, every command and calibrate alike."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from labelimg_rel.camera import Camera
from labelimg_rel.cli import main
from labelimg_rel.pose_session import PoseSession
from labelimg_rel.pose_track import LoadReport, PoseTrack
from labelimg_rel.sync import sync

MS = 1_000_000
T0 = 1_650_000_000_000_000_000
PERIOD_NS = 33_333_333  # a 30 Hz pose topic


def arm(t_s: np.ndarray) -> np.ndarray:
    t = np.asarray(t_s, dtype=np.float64)
    return np.stack([0.5 + 0.3 * np.sin(1.3 * t), 0.25 * np.sin(1.7 * t + 1.0),
                     0.3 + 0.2 * np.sin(2.3 * t + 2.0)], axis=-1)


def write_poses(path, stamps: np.ndarray) -> np.ndarray:
    xyz = arm((stamps - T0) / 1e9)
    lines = ["timestamp,x,y,z"] + [f"{s},{x:.9f},{y:.9f},{z:.9f}"
                                   for s, (x, y, z) in zip(stamps, xyz, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return np.round(xyz, 9)


def write_images(folder, stamps, size=(64, 48)) -> list[str]:
    folder.mkdir(parents=True)
    Image.new("RGB", size, (90, 120, 150)).save(folder / "frame.png", compress_level=1)
    png = (folder / "frame.png").read_bytes()
    (folder / "frame.png").unlink()
    names = [f"{int(s)}.png" for s in stamps]
    for name in names:
        (folder / name).write_bytes(png)
    return names


def blend(stamps: np.ndarray, xyz: np.ndarray, t: int) -> np.ndarray:
    i = int(np.searchsorted(stamps, t)) - 1
    w = (t - stamps[i]) / (stamps[i + 1] - stamps[i])
    return xyz[i] * (1 - w) + xyz[i + 1] * w


def checked(capsys, *argv: str) -> dict:
    code = main(["poses", "check", *argv, "--json"])
    assert code in (0, 1), capsys.readouterr().err
    return json.loads(capsys.readouterr().out)


def test_a_30hz_topic_is_interpolated_at_the_default_tolerance(tmp_path, capsys):
    stamps = T0 + np.arange(60, dtype=np.int64) * PERIOD_NS
    xyz = write_poses(tmp_path / "poses.csv", stamps)
    # 10 ms after a pose: the next one is 23 ms away, beyond the default 20 ms tolerance.
    images = stamps[5:50:5] + 10 * MS
    write_images(tmp_path / "images", images)
    out = checked(capsys, str(tmp_path / "images"), str(tmp_path / "poses.csv"), "--interpolate")
    assert out["matched"] == len(images)
    for entry in out["images"]:
        want = blend(stamps, xyz, entry["stamp_ns"])
        assert np.allclose(entry["position"], want, atol=1e-9), entry


def test_a_gap_longer_than_max_gap_is_not_interpolated(tmp_path, capsys):
    stamps = T0 + np.arange(60, dtype=np.int64) * PERIOD_NS
    stamps = np.concatenate([stamps[:30], stamps[30:] + 500 * MS])  # the recording paused
    xyz = write_poses(tmp_path / "poses.csv", stamps)
    middle = int(stamps[29] + (stamps[30] - stamps[29]) // 2)
    write_images(tmp_path / "images", [middle])
    args = [str(tmp_path / "images"), str(tmp_path / "poses.csv"), "--interpolate"]
    assert checked(capsys, *args)["matched"] == 0  # 266 ms from either pose: unmatched
    wide = checked(capsys, *args, "--max-gap-ms", "600")
    assert wide["matched"] == 1
    assert np.allclose(wide["images"][0]["position"], blend(stamps, xyz, middle), atol=1e-9)


def test_default_max_gap_is_three_median_pose_periods():
    from labelimg_rel.sync import MAX_GAP_PERIODS, default_max_gap_ms

    stamps = T0 + np.arange(100, dtype=np.int64) * PERIOD_NS
    stamps[50:] += 400 * MS  # one long gap does not move the median
    track = PoseTrack(stamps, np.zeros((100, 3)), "plain", "timestamp", "mem", None,
                      LoadReport())
    assert MAX_GAP_PERIODS == 3
    assert default_max_gap_ms(track) == pytest.approx(3 * PERIOD_NS / 1e6)
    one = PoseTrack(stamps[:1], np.zeros((1, 3)), "plain", "timestamp", "mem", None,
                    LoadReport())
    assert default_max_gap_ms(one) == 0.0
    # Two poses 3 periods apart are bridged, 3.2 periods apart are not.
    far = PoseTrack(np.array([T0, T0 + 32 * PERIOD_NS // 10, T0 + 64 * PERIOD_NS // 10]),
                    np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]]), "plain", "timestamp",
                    "mem", None, LoadReport())
    res = sync(np.array([T0 + 16 * PERIOD_NS // 10]), far, interpolate=True,
               max_gap_ms=3 * PERIOD_NS / 1e6)
    assert not res.matched[0]


def test_window_session_and_poses_check_give_the_same_positions(tmp_path, capsys):
    stamps = T0 + np.arange(90, dtype=np.int64) * PERIOD_NS
    write_poses(tmp_path / "poses.csv", stamps)
    rng = np.random.default_rng(3)
    images = np.sort(T0 + rng.integers(0, 89 * PERIOD_NS, 20))
    names = write_images(tmp_path / "images", images)
    out = checked(capsys, str(tmp_path / "images"), str(tmp_path / "poses.csv"), "--interpolate")
    from labelimg_rel.formats.pose_sources import load_pose_source

    session = PoseSession(interpolate=True)
    session.set_track(load_pose_source(str(tmp_path / "poses.csv")))
    session.set_images(names)
    by_name = {e["image"]: e["position"] for e in out["images"]}
    for name in names:
        pos = session.position_for(name)
        assert pos is not None and by_name[name] is not None
        assert np.allclose([pos.x, pos.y, pos.z], by_name[name], atol=0), name


def _camera() -> Camera:
    centre = np.array([0.5, 0.0, 0.3])
    eye = centre + [-0.1, -0.9, 0.4]
    z = (centre - eye) / np.linalg.norm(centre - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    rot = np.stack([x, np.cross(z, x), z])
    k = np.array([[1000.0, 0.0, 960.0], [0.0, 1000.0, 540.0], [0.0, 0.0, 1.0]])
    return Camera.from_krt(k, rot, -rot @ eye, image_size=(1920, 1080))


def test_calibrate_interpolates_a_30hz_topic_as_poses_check_does(tmp_path, capsys):
    """Clicks on exactly the interpolated positions: calibrate must fit them with no error, so
    it interpolated by the same rule (the nearest pose is centimetres off at 30 Hz)."""
    stamps = T0 + np.arange(300, dtype=np.int64) * PERIOD_NS
    xyz = write_poses(tmp_path / "poses.csv", stamps)
    images = stamps[10:290:20] + 10 * MS + np.arange(14) * 97_000
    names = write_images(tmp_path / "images", images, (1920, 1080))
    uv = _camera().project(np.array([blend(stamps, xyz, int(t)) for t in images]))
    rows = ["image,u,v"] + [f"{n},{u:.6f},{v:.6f}" for n, (u, v) in zip(names, uv, strict=True)]
    (tmp_path / "points.csv").write_text("\n".join(rows) + "\n")
    code = main(["calibrate", str(tmp_path / "images"), str(tmp_path / "poses.csv"),
                 "--points", str(tmp_path / "points.csv"), "-o", str(tmp_path / "camera.json")])
    printed = capsys.readouterr()
    assert code == 0, printed.err
    printed = printed.out
    assert "14 points: 14 inliers" in printed
    rms = json.loads((tmp_path / "camera.json").read_text())["calibration"]["rms_px"]
    assert rms < 0.01, printed


@pytest.mark.parametrize("command", [["poses", "check"], ["export", "vg"], ["calibrate"],
                                     ["check"], ["suggest"], ["propagate"]])
def test_help_states_the_interpolation_rule(command, capsys):
    with pytest.raises(SystemExit):
        main([*command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--max-gap-ms" in text and "median pose period" in text
