"""The default demo is calibratable: its 12 frames' end-effector positions span all three
directions, so README's calibration walk (click the end effector, run calibrate) works on it."""

from __future__ import annotations

import json

import numpy as np

from labelimg_rel.camera_io import load_camera
from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc


def test_the_default_demo_calibrates(tmp_path, capsys):
    demo = tmp_path / "demo"
    assert main(["demo", str(demo)]) == 0  # the defaults: 12 frames at 1920x1080
    truth = sorted((demo / "truth").iterdir())
    assert len(truth) == 12
    xyz = []
    for path in truth:
        pos = read_voc(path).robot_position
        xyz.append([pos.x, pos.y, pos.z])
    # Where a person clicks: the drawn end effector, to half a pixel.
    uv = np.round(load_camera(str(demo / "camera.json")).project(np.array(xyz)) * 2) / 2
    rows = ["image,u,v"] + [f"{p.stem}.jpg,{u:g},{v:g}" for p, (u, v) in zip(truth, uv,
                                                                              strict=True)]
    (tmp_path / "points.csv").write_text("\n".join(rows) + "\n")
    capsys.readouterr()
    code = main(["calibrate", str(demo / "images"), str(demo / "poses.csv"), "--points",
                 str(tmp_path / "points.csv"), "-o", str(tmp_path / "camera.json")])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert "12 points: 12 inliers" in out.out
    fitted = json.loads((tmp_path / "camera.json").read_text())
    assert fitted["calibration"]["rms_px"] < 1.0
