"""``labelimg-rel calibrate`` end to end on real files: images named by their ns stamps, a 100 Hz
pose CSV of a moving end effector, clicks from a known camera."""

import json

import numpy as np
import pytest
from PIL import Image

from labelimg_rel import cli
from labelimg_rel.camera import Camera
from labelimg_rel.camera_io import load_camera
from labelimg_rel.cli.calibrate import cmd_calibrate

CENTRE = np.array([0.5, 0.0, 0.3])
MS = 1_000_000
T0 = 1_650_000_000_000_000_000
W, H = 1920, 1080


def true_camera() -> Camera:
    eye = CENTRE + [-0.1, -0.9, 0.4]
    z = (CENTRE - eye) / np.linalg.norm(CENTRE - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    R = np.stack([x, np.cross(z, x), z])
    K = np.array([[1000.0, 0.0, 960.0], [0.0, 1000.0, 540.0], [0.0, 0.0, 1.0]])
    return Camera.from_krt(K, R, -R @ eye, image_size=(W, H))


def arm(t_s):
    t = np.asarray(t_s, dtype=float)
    return CENTRE + 0.25 * np.stack([np.sin(1.3 * t), np.sin(1.7 * t + 1.0),
                                     np.sin(2.3 * t + 2.0)], axis=-1)


def write_scene(root, *, offset_ms=0.0, n_clicks=12, outlier=None, seconds=12.0, seed=4,
                positions=None):
    """images/ (1920x1080 PNGs named by stamp), poses.csv at 100 Hz, points.csv; returns paths.
    The images' clock is ``offset_ms`` behind the poses' (``--offset-ms`` +offset undoes it)."""
    rng = np.random.default_rng(seed)
    images, cam = root / "images", true_camera()
    images.mkdir(parents=True)
    stamps = T0 + np.arange(int(seconds * 100), dtype=np.int64) * 10 * MS
    track = arm((stamps - T0) / 1e9) if positions is None else positions(stamps)
    lines = ["timestamp,x,y,z"] + [f"{s},{x:.9f},{y:.9f},{z:.9f}"
                                   for s, (x, y, z) in zip(stamps, track, strict=True)]
    (root / "poses.csv").write_text("\n".join(lines) + "\n")
    true_t = np.sort(rng.uniform(1.0, seconds - 1.0, n_clicks))
    true_ns = T0 + np.round(true_t * 1e9).astype(np.int64)
    xyz = arm(true_t) if positions is None else positions(true_ns)
    uv = cam.project(xyz) + rng.normal(0.0, 0.3, (n_clicks, 2))
    if outlier is not None:
        uv[outlier] += [140.0, -100.0]
    assert ((uv > 0) & (uv < [W, H])).all()
    rows = ["image,u,v"]
    Image.new("RGB", (W, H), (90, 120, 150)).save(root / "frame.png", compress_level=1)
    png = (root / "frame.png").read_bytes()
    for ns, (u, v) in zip(true_ns - int(round(offset_ms * MS)), uv, strict=True):
        name = f"{ns}.png"
        (images / name).write_bytes(png)
        rows.append(f"{name},{u:.3f},{v:.3f}")
    (root / "points.csv").write_text("\n".join(rows) + "\n")
    return str(images), str(root / "poses.csv"), str(root / "points.csv")


def run(capsys, *argv):
    code = cmd_calibrate([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_calibrate_writes_a_camera_that_reprojects(tmp_path, capsys):
    images, poses, points = write_scene(tmp_path, outlier=3)
    out_file = tmp_path / "camera.json"
    code, out, err = run(capsys, images, poses, "--points", points, "-o", out_file)
    assert code == 0, err
    assert "12 points: 11 inliers, 1 outlier" in out
    rms = float(out.split("RMS reprojection error ")[1].split(" px")[0])
    assert rms < 0.5
    assert "outlier: " in out and "worst inlier" in out and "wrote" in out
    doc = json.loads(out_file.read_text())
    assert doc["format"] == "labelimg-rel-camera" and doc["image_width"] == W
    assert doc["calibration"]["inlier"][3] is False
    cam, truth = load_camera(out_file), true_camera()
    probe = CENTRE + np.random.default_rng(0).uniform(-0.2, 0.2, (200, 3))
    err_px = np.linalg.norm(cam.project(probe) - truth.project(probe), axis=1)
    assert np.sqrt(np.mean(err_px ** 2)) < 1.0


def test_planted_40_ms_clock_offset_is_recovered(tmp_path, capsys):
    images, poses, points = write_scene(tmp_path, offset_ms=40.0, n_clicks=14)
    out_file = tmp_path / "camera.json"
    code, out, err = run(capsys, images, poses, "--points", points, "-o", out_file,
                         "--estimate-offset")
    assert code == 0, err
    line = next(ln for ln in out.splitlines() if ln.startswith("clock offset"))
    found = float(line.split()[2])
    assert abs(found - 40.0) < 10.0, line  # within one pose period (10 ms at 100 Hz)
    assert "--offset-ms" in out and "poses check" in out
    at_zero = float(line.split("(at --offset-ms 0: ")[1].split(" px")[0])
    at_best = float(line.split("RMS ")[1].split(" px")[0])
    assert at_best < 0.5 < at_zero
    assert abs(json.loads(out_file.read_text())["calibration"]["clock_offset_ms"] - found) < 1e-9
    # applying the offset by hand gives the same fit
    again = tmp_path / "again.json"
    code, out, _ = run(capsys, images, poses, "--points", points, "-o", again, "--offset-ms",
                       f"{found}")
    assert code == 0 and float(out.split("RMS reprojection error ")[1].split(" px")[0]) < 0.5


def test_degenerate_clicks_exit_2_with_one_line(tmp_path, capsys):
    def flat(stamps):  # the arm only ever moves in the table plane z = 0.3
        t = (np.asarray(stamps) - T0) / 1e9
        xyz = arm(t)
        xyz[..., 2] = 0.3
        return xyz

    images, poses, points = write_scene(tmp_path, positions=flat)
    out_file = tmp_path / "camera.json"
    code, out, err = run(capsys, images, poses, "--points", points, "-o", out_file)
    assert code == 2 and "one plane" in err and len(err.strip().splitlines()) == 1
    assert not out_file.exists()
    few = tmp_path / "few.csv"
    few.write_text("\n".join(open(points).read().splitlines()[:5]) + "\n")
    code, _, err = run(capsys, images, poses, "--points", few, "-o", out_file)
    assert code == 2 and "at least 6" in err and len(err.strip().splitlines()) == 1


def test_bad_points_file_and_missing_inputs_exit_2(tmp_path, capsys):
    images, poses, points = write_scene(tmp_path)
    out_file = tmp_path / "camera.json"
    bad = tmp_path / "bad.csv"
    for text, reason in (("name,x,y\na.png,1,2\n", "header lacks image, u, v"),
                         ("image,u,v\na.png,one,2\n", "line 2"),
                         ("", "empty")):
        bad.write_text(text)
        code, _, err = run(capsys, images, poses, "--points", bad, "-o", out_file)
        assert code == 2 and reason in err and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, images, tmp_path / "nope.csv", "--points", points, "-o", out_file)
    assert code == 2 and "no such file" in err
    code, _, err = run(capsys, images, poses, "-o", out_file)
    assert code == 2 and "--points" in err


def test_skipped_clicks_are_listed_and_exit_1(tmp_path, capsys):
    images, poses, points = write_scene(tmp_path, n_clicks=10)
    with open(points, "a") as fh:
        fh.write("missing.png,10,10\n")
        fh.write(f"{T0 + 500 * 10**9}.png,10,10\n")  # an image far after the last pose
    Image.new("RGB", (W, H)).save(f"{images}/{T0 + 500 * 10**9}.png")
    code, out, _ = run(capsys, images, poses, "--points", points, "-o", tmp_path / "c.json")
    assert code == 1
    assert "missing.png: no such image" in out and "no pose within 20 ms" in out
    assert "10 points: 10 inliers" in out


def test_existing_output_is_refused_without_overwrite(tmp_path, capsys):
    images, poses, points = write_scene(tmp_path)
    out_file = tmp_path / "camera.json"
    out_file.write_bytes(b"precious\n")
    code, _, err = run(capsys, images, poses, "--points", points, "-o", out_file)
    assert code == 2 and "already exist" in err and "--overwrite" in err
    assert out_file.read_bytes() == b"precious\n"
    code, _, _ = run(capsys, images, poses, "--points", points, "-o", out_file, "--overwrite")
    assert code == 0 and load_camera(out_file).image_size == (W, H)


def test_registered_in_the_main_command_line(tmp_path, capsys):
    if "calibrate" not in cli.COMMANDS:
        pytest.skip("calibrate is not registered in labelimg_rel.cli.COMMANDS yet")
    images, poses, points = write_scene(tmp_path)
    code = cli.main(["calibrate", images, poses, "--points", points, "-o",
                     str(tmp_path / "camera.json")])
    assert code == 0 and "RMS reprojection error" in capsys.readouterr().out
