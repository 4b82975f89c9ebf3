"""With a camera the export carries the robot's pixel: ``robot_pixel`` [u, v] in image_data.json
and ``robot_pixels`` (I, 2) in the SGG h5, NaN / null where no position is known."""

import json

import h5py
import numpy as np

from labelimg_rel.camera_io import load_camera
from labelimg_rel.cli import main


def test_robot_pixel_is_the_projected_position(demo_data, tmp_path):
    out = tmp_path / "vg"
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o",
                 str(out), "--poses", demo_data["poses"], "--camera", demo_data["camera"],
                 "--sgg", "--include-unlabelled"]) == 0
    data = json.loads((out / "image_data.json").read_text())
    camera = load_camera(demo_data["camera"])
    with h5py.File(out / "VG-SGG-with-attri.h5", "r") as h5:
        pixels = h5["robot_pixels"][:]
    for i, d in enumerate(data):
        rp = d["robot_position"]
        want = camera.project(np.array([[rp["x"], rp["y"], rp["z"]]]))[0]
        assert d["robot_pixel"] == [round(float(want[0]), 2), round(float(want[1]), 2)]
        np.testing.assert_allclose(pixels[i], want, atol=0.01)


def test_without_a_camera_the_pixel_is_null(demo_data, tmp_path):
    out = tmp_path / "vg"
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o",
                 str(out), "--poses", demo_data["poses"], "--sgg"]) == 0
    assert all(d["robot_pixel"] is None for d in json.loads((out / "image_data.json").read_text()))
    with h5py.File(out / "VG-SGG-with-attri.h5", "r") as h5:
        assert np.isnan(h5["robot_pixels"][:]).all()
