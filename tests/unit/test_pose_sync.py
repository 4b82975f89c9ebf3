"""Sync images to poses: nearest within tolerance, clock offset, interpolation, unmatched frames."""

import json

import numpy as np

from labelimg_rel.cli import main
from labelimg_rel.formats.image_stamps import load_image_stamps, stamp_from_name
from labelimg_rel.pose_track import LoadReport, PoseTrack
from labelimg_rel.sync import sync

MS = 1_000_000
T0 = 1650000000_000000000


def track(period_ms=10, n=100, jitter_ms=0.0, seed=0):
    rng = np.random.default_rng(seed)
    stamps = T0 + np.arange(n, dtype=np.int64) * period_ms * MS
    stamps = stamps + (rng.uniform(-jitter_ms, jitter_ms, n) * MS).astype(np.int64)
    xyz = np.stack([np.arange(n) * 0.01, np.zeros(n), np.ones(n)], axis=1)
    return PoseTrack(np.sort(stamps), xyz, "plain", "timestamp", "mem", None, LoadReport())


def test_nearest_pose_with_jitter():
    tr = track(jitter_ms=2.0)
    images = T0 + np.array([0, 203, 498]) * MS
    res = sync(images, tr)
    assert res.matched.all()
    for i, t in enumerate(images):
        assert res.pose_stamps[i] == tr.stamps_ns[np.argmin(np.abs(tr.stamps_ns - t))]
    assert (np.abs(res.dt_ns) <= 7 * MS).all()


def test_unmatched_outside_tolerance_is_never_snapped():
    tr = track(n=10)  # poses cover 0..90 ms
    res = sync(T0 + np.array([50, 200, -500]) * MS, tr, tolerance_ms=20)
    assert res.matched.tolist() == [True, False, False]
    assert np.isnan(res.xyz[1]).all() and res.position(1) is None


def test_clock_offset_shifts_image_times():
    tr = track(n=10)
    images = T0 + np.array([150]) * MS  # 60 ms after the last pose
    assert not sync(images, tr).matched[0]
    shifted = sync(images, tr, offset_ms=-70)
    assert shifted.matched[0] and shifted.pose_stamps[0] == T0 + 80 * MS


def test_linear_interpolation_between_neighbours():
    tr = track(period_ms=10)
    res = sync(T0 + np.array([25 * MS + 0]), tr, interpolate=True)
    np.testing.assert_allclose(res.xyz[0], [0.025, 0.0, 1.0])
    near = sync(T0 + np.array([25 * MS]), tr)
    assert near.xyz[0][0] in (0.02, 0.03)


def test_image_stamps_from_names_and_lists(tmp_path):
    assert stamp_from_name("1650000000123456789.jpg") == 1650000000123456789
    assert stamp_from_name("1305031102.175304.png") == 1305031102175304000
    assert stamp_from_name("1650000000_500.jpg") == 1650000000000000500
    assert stamp_from_name("frame7.png") is None
    euroc = tmp_path / "data.csv"
    euroc.write_text("#timestamp [ns],filename\n1403636579763555584,1403636579763555584.png\n")
    assert load_image_stamps(euroc) == {"1403636579763555584.png": 1403636579763555584}
    tum = tmp_path / "rgb.txt"
    tum.write_text("# color images\n# timestamp filename\n"
                   "1305031102.175304 rgb/1305031102.175304.png\n")
    assert load_image_stamps(tum) == {"1305031102.175304.png": 1305031102175304000}
    pairs = tmp_path / "stamps.csv"
    pairs.write_text("image,stamp\nframe7.png,1650000000.25\n")
    assert load_image_stamps(pairs) == {"frame7.png": 1650000000250000000}


def test_poses_check_cli_on_the_demo(tmp_path, capsys):
    main(["demo", str(tmp_path / "d"), "-n", "6", "--width", "320", "--height", "180"])
    capsys.readouterr()
    code = main(["poses", "check", str(tmp_path / "d" / "images"),
                 str(tmp_path / "d" / "poses.csv"), "--json"])
    report = json.loads(capsys.readouterr().out)
    assert code == 0
    assert report["layout"] == "rostopic-pose"
    assert report["matched"] == 6 and report["unmatched"] == 0
    first = report["images"][0]
    assert set(first) == {"image", "stamp_ns", "pose_stamp_ns", "dt_ms", "position"}
    assert abs(first["dt_ms"]) <= 20 and len(first["position"]) == 3
    code = main(["poses", "check", str(tmp_path / "d" / "images"),
                 str(tmp_path / "d" / "poses.csv"), "--offset-ms", "10000"])
    out = capsys.readouterr().out
    assert code == 1 and "0 matched, 6 unmatched" in out
