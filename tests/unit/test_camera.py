"""Camera model: DLT recovers a perspective camera, survives a wrong click, refuses degenerate
point sets; known cameras load from camera.json and ROS camera_info; the clock offset is found."""

import json
import os
import sys

import numpy as np
import pytest

from labelimg_rel.camera import (
    CalibrationError,
    Camera,
    decompose,
    estimate_offset,
    fit_dlt,
)
from labelimg_rel.camera_io import load_camera, save_camera
from labelimg_rel.errors import AnnotationFileError, RefusedError
from labelimg_rel.formats.camera_file import parse_yaml
from labelimg_rel.pose_track import LoadReport, PoseTrack

CENTRE = np.array([0.5, 0.0, 0.3])  # the middle of the workspace, robot base frame (m)
K_TRUE = np.array([[1000.0, 0.0, 960.0], [0.0, 1000.0, 540.0], [0.0, 0.0, 1.0]])
MS = 1_000_000
T0 = 1_650_000_000_000_000_000


def look_at(eye, target, up=(0.0, 0.0, 1.0)):
    """Camera-from-base rotation and translation of a camera at ``eye`` looking at ``target``."""
    eye, target, up = (np.asarray(v, dtype=float) for v in (eye, target, up))
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    R = np.stack([x, np.cross(z, x), z])
    return R, -R @ eye


def true_camera() -> Camera:
    """1920x1080, f = 1000 px, 1 m from the middle of a 0.6 m workspace: strong perspective."""
    R, t = look_at(CENTRE + [-0.1, -0.9, 0.4], CENTRE)
    return Camera.from_krt(K_TRUE, R, t, image_size=(1920, 1080), source="truth")


def spread_points(rng, n=8):
    """Clicks spread over the 0.6 m cube: corners pulled in, jittered (as a careful user would)."""
    corners = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    base = np.resize(corners, (n, 3)) * 0.25
    return CENTRE + base + rng.uniform(-0.05, 0.05, (n, 3))


def affine_rms(X, uv):
    """Best affine camera's RMS: large when the scene has real perspective."""
    A = np.hstack([X, np.ones((len(X), 1))])
    sol = np.linalg.lstsq(A, uv, rcond=None)[0]
    return float(np.sqrt(np.mean(np.sum((A @ sol - uv) ** 2, axis=1))))


def test_dlt_recovers_a_perspective_camera_from_8_noisy_points():
    cam, rng = true_camera(), np.random.default_rng(7)
    X = spread_points(rng)
    uv_true = cam.project(X)
    assert ((uv_true > 0) & (uv_true < [1920, 1080])).all()
    assert affine_rms(X, uv_true) > 10.0  # an affine model cannot fit this scene
    uv = uv_true + rng.normal(0.0, 0.3, uv_true.shape)
    res = fit_dlt(X, uv)
    assert res.rms_px < 0.5 and res.inliers.all() and res.n_points == 8
    assert res.residuals_px.shape == (8,)
    # the recovered camera agrees with the true one across the workspace, not only at the clicks
    probe = CENTRE + rng.uniform(-0.25, 0.25, (400, 3))
    err = np.linalg.norm(res.camera.project(probe) - cam.project(probe), axis=1)
    assert np.sqrt(np.mean(err ** 2)) < 1.5
    K, _, _ = decompose(res.camera.P)
    assert abs(K[0, 0] - 1000) < 30 and abs(K[0, 2] - 960) < 30
    np.testing.assert_allclose(res.camera.center, CENTRE + [-0.1, -0.9, 0.4], atol=0.03)


def test_noise_free_fit_is_exact_and_decomposes():
    cam, rng = true_camera(), np.random.default_rng(1)
    X = CENTRE + rng.uniform(-0.3, 0.3, (12, 3))
    res = fit_dlt(X, cam.project(X))
    assert res.rms_px < 1e-6
    K, R, t = decompose(res.camera.P)
    np.testing.assert_allclose(K, K_TRUE, atol=1e-4)
    np.testing.assert_allclose(R, cam.R, atol=1e-7)
    np.testing.assert_allclose(t, cam.t, atol=1e-7)


def test_one_gross_outlier_is_flagged_and_does_not_pull_the_fit():
    cam, rng = true_camera(), np.random.default_rng(7)
    X = spread_points(rng)
    uv = cam.project(X) + rng.normal(0.0, 0.3, (8, 2))
    uv[5] += [120.0, -160.0]  # 200 px off: a click on the wrong thing
    res = fit_dlt(X, uv)
    assert res.inliers.tolist() == [True] * 5 + [False] + [True] * 2
    assert res.rms_px < 0.5
    assert res.residuals_px[5] > 150
    plain = fit_dlt(X, uv, robust=False)
    assert plain.inliers.all() and plain.rms_px > 10  # without the robust step it is pulled


def test_several_outliers_among_many_points():
    cam, rng = true_camera(), np.random.default_rng(3)
    X = CENTRE + rng.uniform(-0.3, 0.3, (30, 3))
    uv = cam.project(X) + rng.normal(0.0, 1.0, (30, 2))
    bad = [2, 11, 19, 27]
    uv[bad] += rng.uniform(30, 80, (4, 2)) * rng.choice([-1, 1], (4, 2))
    res = fit_dlt(X, uv)
    assert sorted(np.flatnonzero(~res.inliers).tolist()) == bad
    assert res.rms_px < 1.5


@pytest.mark.parametrize("make, reason", [
    (lambda X: X[:5], "at least 6"),
    (lambda X: np.column_stack([X[:, 0], X[:, 1], np.full(len(X), 0.3)]), "one plane"),
    (lambda X: CENTRE + np.outer(np.linspace(-0.3, 0.3, len(X)), [1.0, 0.5, 0.2]), "one line"),
    (lambda X: np.repeat(X[:3], 4, axis=0)[:len(X)], "one plane"),
    (lambda X: np.repeat(X[:5], 2, axis=0)[:len(X)], "distinct"),
])
def test_degenerate_point_sets_are_refused(make, reason):
    cam, rng = true_camera(), np.random.default_rng(2)
    X = make(CENTRE + rng.uniform(-0.3, 0.3, (10, 3)))
    with pytest.raises(CalibrationError, match=reason):
        fit_dlt(X, cam.project(X) + rng.normal(0, 0.3, (len(X), 2)))


def test_identical_pixels_and_bad_arrays_are_refused():
    X = CENTRE + np.random.default_rng(0).uniform(-0.3, 0.3, (8, 3))
    with pytest.raises(CalibrationError, match="same pixel"):
        fit_dlt(X, np.full((8, 2), 500.0))
    with pytest.raises(CalibrationError, match="finite"):
        fit_dlt(X, np.full((8, 2), np.nan))
    with pytest.raises(CalibrationError, match="need"):
        fit_dlt(X, np.zeros((7, 2)))


def test_points_behind_the_camera_project_to_nan():
    cam = true_camera()
    behind = 2 * cam.center - CENTRE  # mirror the workspace through the camera centre
    uv = cam.project(np.array([CENTRE, behind]))
    assert np.isfinite(uv[0]).all() and np.isnan(uv[1]).all()
    np.testing.assert_allclose(uv[0], [960, 540], atol=1e-6)


def _write(path, text):
    path.write_text(text)
    return str(path)


def _T_camera_base(cam):
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = cam.R, cam.t
    return T


ROS_YAML = """\
image_width: 1920
image_height: 1080
camera_name: head_camera  # written by camera_calibration
camera_matrix:
  rows: 3
  cols: 3
  data: [1000.0, 0.0, 960.0, 0.0, 1000.0, 540.0, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
T_camera_base:
  rows: 4
  cols: 4
  data: [{T}]
"""


def test_load_ros_camera_info_yaml_with_transform(tmp_path):
    cam = true_camera()
    T = ", ".join(f"{v:.12g}" for v in _T_camera_base(cam).ravel())
    loaded = load_camera(_write(tmp_path / "ost.yaml", ROS_YAML.replace("{T}", T)))
    X = CENTRE + np.random.default_rng(0).uniform(-0.3, 0.3, (20, 3))
    np.testing.assert_allclose(loaded.project(X), cam.project(X), atol=1e-6)
    assert loaded.image_size == (1920, 1080)


def test_load_camera_info_json_variants(tmp_path):
    cam = true_camera()
    X = CENTRE + np.random.default_rng(0).uniform(-0.3, 0.3, (20, 3))
    T = _T_camera_base(cam)
    ros1 = {"height": 1080, "width": 1920, "distortion_model": "plumb_bob", "D": [0.0] * 5,
            "K": K_TRUE.ravel().tolist(), "camera_from_base": T.tolist()}
    ros2 = {"camera_info": {"k": K_TRUE.ravel().tolist(), "d": []},
            "T_base_camera": np.linalg.inv(T).ravel().tolist()}
    for i, doc in enumerate((ros1, ros2)):
        loaded = load_camera(_write(tmp_path / f"c{i}.json", json.dumps(doc)))
        np.testing.assert_allclose(loaded.project(X), cam.project(X), atol=1e-6)


def test_distortion_is_applied_when_given(tmp_path):
    cam = true_camera()
    doc = {"K": K_TRUE.tolist(), "D": [-0.2, 0.05, 0.0, 0.0, 0.0], "distortion_model":
           "plumb_bob", "T_camera_base": _T_camera_base(cam).tolist()}
    loaded = load_camera(_write(tmp_path / "d.json", json.dumps(doc)))
    corner = cam.R.T @ (np.array([0.3, 0.2, 1.0]) - cam.t)  # off axis, 1 m in front
    plain, bent = cam.project(corner[None])[0], loaded.project(corner[None])[0]
    r_plain, r_bent = (np.linalg.norm(p - [960, 540]) for p in (plain, bent))
    assert r_bent < r_plain - 5  # barrel distortion pulls points towards the centre


def test_save_and_load_round_trip(tmp_path):
    cam, rng = true_camera(), np.random.default_rng(7)
    X = spread_points(rng)
    res = fit_dlt(X, cam.project(X) + rng.normal(0, 0.3, (8, 2)))
    res.camera.image_size = (1920, 1080)
    path = tmp_path / "camera.json"
    save_camera(res.camera, path, res)
    doc = json.loads(path.read_text())
    assert doc["format"] == "labelimg-rel-camera" and doc["calibration"]["points"] == 8
    again = load_camera(path)
    np.testing.assert_allclose(again.P, res.camera.P)
    np.testing.assert_allclose(again.K, res.camera.K)
    assert again.image_size == (1920, 1080)
    known = tmp_path / "known.json"
    save_camera(cam, known)
    np.testing.assert_allclose(load_camera(known).project(X), cam.project(X), atol=1e-9)
    os.chmod(known, 0o444)  # refused by its mode bits, even for root
    with pytest.raises(RefusedError):
        save_camera(cam, known)
    assert json.loads(known.read_text())["source"] == "truth"


@pytest.mark.parametrize("name, text, reason", [
    ("a.json", "{\"K\": [1, 2", "not valid JSON: line 1"),
    ("a.json", "[1, 2]", "mapping"),
    ("a.json", "{\"K\": [1, 0, 1, 0, 1, 1, 0, 0, 1]}", "no camera-from-base transform"),
    ("a.json", "{\"K\": [1, 0, 1], \"T_camera_base\": []}", "expected 3x3"),
    ("a.json", "{\"K\": [0, 0, 0, 0, 0, 0, 0, 0, 0]}", "not a calibrated camera matrix"),
    ("a.json", "{\"width\": 3}", "no intrinsics"),
    ("a.json", "{\"K\": [[1,0,1],[0,1,1],[0,0,1]], \"T_camera_base\": "
               "[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]}", "not a rotation"),
    ("a.json", "{\"format\": \"labelimg-rel-camera\", \"P\": [[1, 2]]}", "P: expected 3x4"),
    ("a.json", "{\"format\": \"labelimg-rel-camera\", \"version\": 9, \"P\": []}", "version"),
    ("a.json", "{\"K\": [1,0,1,0,1,1,0,0,1], \"D\": [0.1], \"distortion_model\": \"weird\"}",
     "not supported"),
    ("a.yaml", "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 2\n", "not valid YAML: line 5"),
    ("a.yaml", "camera_matrix: |\n  text\n", "camera_matrix: not a list of numbers"),
    ("a.yaml", "just words\n", "mapping"),
    ("a.yaml", "", "empty file"),
    ("a.yaml", "- 1\n- 2\n", "mapping"),
    ("a.yaml", "K:\n\t- 1\n", "not valid YAML: line 2"),
    ("a.yaml", "K: 1\nK: 2\n", "not valid YAML: line 2"),
    ("a.yaml", "a: &x [1, 2]\nb: [*x, *x]\n", "line 1: a YAML anchor that an alias repeats"),
    ("a.yaml", "K: !!python/object:os.system [ls]\n", "not valid YAML: line 1"),
    ("a.yaml", "K: " + "[" * 17 + "]" * 17 + "\n", "nested more than 16 deep"),
    ("a.yaml", "K: [" + "1, " * 5000 + "1]\n", "more than 4,096 values"),
    ("a.yaml", "name: 'a [[[[[[[[[[[[[[[[[[ b' # [[[[[[[[[[[[[[[[[[[\n", "no intrinsics"),
])
def test_malformed_camera_files_give_one_line_reasons(tmp_path, name, text, reason):
    with pytest.raises(AnnotationFileError, match=reason) as info:
        load_camera(_write(tmp_path / name, text))
    assert "\n" not in str(info.value)
    with pytest.raises(AnnotationFileError, match="cannot read"):
        load_camera(tmp_path / "missing.json")


def test_yaml_as_ros_and_opencv_write_it():
    doc = parse_yaml("%YAML:1.0\n---\nK: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                     "   data: [ 1., 0., 2.,\n      0., 1., 3., 0., 0., 1. ]\n"
                     "name: 'cam # 1'  # the camera's name\nflags: {a: 1, b: [true, null]}\n"
                     "D:\n- 0.1\n- -2e-3\n- 1e-05\n---\nignored: 1\n")
    assert doc["K"] == {"rows": 3, "cols": 3, "dt": "d",
                        "data": [1.0, 0.0, 2.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0]}
    assert doc["name"] == "cam # 1"  # a '#' inside quotes is no comment
    assert doc["flags"] == {"a": 1, "b": [True, None]} and doc["D"] == [0.1, -0.002, 1e-05]
    assert "ignored" not in doc


def test_yaml_quoted_commas_and_marks_stay_in_their_strings():
    doc = parse_yaml('names: ["a, b", 2, \'c]d\', "e: f"]\nmodel: "plumb_bob"  # ROS\n')
    assert doc == {"names": ["a, b", 2, "c]d", "e: f"], "model": "plumb_bob"}


def test_opencv_calibration_file_loads_as_a_camera(tmp_path):
    """An OpenCV FileStorage YAML (cv::FileStorage writes %YAML:1.0 and !!opencv-matrix) with
    a camera-from-base transform gives the same projection as the camera itself."""
    cam = true_camera()
    T = ", ".join(f"{v:.12g}" for v in _T_camera_base(cam).ravel())
    K = ", ".join(f"{v:.12g}" for v in K_TRUE.ravel())
    text = (f"%YAML:1.0\n---\nimage_width: 1920\nimage_height: 1080\n"
            f"camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ {K} ]\n"
            f"distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n"
            f"   data: [ 0., 0., 0., 0., 0. ]\nT_camera_base: !!opencv-matrix\n   rows: 4\n"
            f"   cols: 4\n   dt: d\n   data: [ {T} ]\n")
    loaded = load_camera(_write(tmp_path / "calib.yml", text))
    X = CENTRE + np.random.default_rng(1).uniform(-0.3, 0.3, (20, 3))
    np.testing.assert_allclose(loaded.project(X), cam.project(X), atol=1e-6)
    assert loaded.image_size == (1920, 1080)


def test_camera_yaml_without_its_library_says_what_to_install(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ruamel.yaml", None)  # import now raises ImportError
    with pytest.raises(AnnotationFileError, match="needs ruamel.yaml") as info:
        load_camera(_write(tmp_path / "ost.yaml", ROS_YAML.replace("{T}", "1")))
    assert "\n" not in str(info.value) and "ost.yaml" in str(info.value)
    cam = true_camera()
    doc = {"K": K_TRUE.tolist(), "T_camera_base": _T_camera_base(cam).tolist()}
    assert load_camera(_write(tmp_path / "c.json", json.dumps(doc))).image_size is None


def moving_track(period_ms=10, seconds=12.0):
    """A 100 Hz end effector sweeping the workspace on three incommensurate sines (~0.4 m/s)."""
    n = int(seconds * 1000 / period_ms)
    stamps = T0 + np.arange(n, dtype=np.int64) * period_ms * MS
    return PoseTrack(stamps, arm_position((stamps - T0) / 1e9), "plain", "timestamp", "mem",
                     None, LoadReport(rows=n))


def arm_position(t_s):
    t = np.asarray(t_s, dtype=float)
    return CENTRE + 0.25 * np.stack([np.sin(1.3 * t), np.sin(1.7 * t + 1.0),
                                     np.sin(2.3 * t + 2.0)], axis=-1)


def test_offset_estimate_recovers_a_planted_40_ms_offset():
    cam, rng = true_camera(), np.random.default_rng(5)
    track = moving_track()
    true_t = np.sort(rng.uniform(1.0, 11.0, 14))  # capture times (s after T0)
    uv = cam.project(arm_position(true_t)) + rng.normal(0, 0.3, (14, 2))
    uv[4] += [150, 90]  # one wrong click as well
    named = T0 + np.round(true_t * 1e9).astype(np.int64) - 40 * MS  # image clock 40 ms behind
    found = estimate_offset(track, named, uv)
    assert abs(found.offset_ms - 40.0) < 10.0, found.offset_ms
    assert abs(found.offset_ms - 40.0) < 2.0  # in practice far better than one pose period
    assert found.result is not None and found.result.rms_px < 0.5
    assert not found.result.inliers[4] and found.used.all() and not found.at_edge
    given = estimate_offset(track, named, uv, camera=cam, search_ms=(-200, 200))
    assert abs(given.offset_ms - 40.0) < 2.0 and given.result is None


def test_offset_estimate_refuses_a_still_arm_and_uncovered_clicks():
    cam, rng = true_camera(), np.random.default_rng(0)
    n = 1000
    stamps = T0 + np.arange(n, dtype=np.int64) * 10 * MS
    spots = spread_points(rng, 8)
    xyz = np.repeat(spots, n // 8, axis=0)  # the arm holds still at 8 places
    track = PoseTrack(stamps, xyz, "plain", "timestamp", "mem", None, LoadReport())
    clicks = T0 + (np.arange(8) * (n // 8) + n // 16) * 10 * MS
    with pytest.raises(CalibrationError, match="hardly changes"):
        estimate_offset(track, clicks, cam.project(spots), search_ms=(-100, 100))
    with pytest.raises(CalibrationError, match="search window"):
        estimate_offset(track, clicks + 20 * 10**9, cam.project(spots))
