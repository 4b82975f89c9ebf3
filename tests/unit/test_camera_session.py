"""The camera session is one plain state: a folder's own camera.json is found (and another
folder's camera never carries over), a bad file is reported and leaves no camera, observers hear
every change, and the end effector's pixel is the synced pose through the camera."""

import json
import os
import shutil

import numpy as np
import pytest

from labelimg_rel.camera_session import CAMERA_FILE, CameraSession
from labelimg_rel.demo import START_NS, _effector_xyz, demo_camera, write_demo
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.pose_session import PoseSession


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    return write_demo(str(tmp_path_factory.mktemp("cam") / "d"), n=8, width=480, height=270)


def _session(demo) -> tuple[CameraSession, PoseSession, list[str]]:
    poses = PoseSession(interpolate=True)
    names = sorted(os.listdir(demo["images"]))
    poses.set_images(names)
    poses.set_track(load_poses(demo["poses"]))
    return CameraSession(poses), poses, names


def test_a_folder_finds_its_own_camera_and_drops_the_last_folders(demo, tmp_path):
    camera, _poses, _names = _session(demo)
    seen = []
    camera.observe(lambda: seen.append(camera.path))
    assert camera.open_folder(demo["labels"], demo["images"]) is None
    assert camera.loaded and camera.path == demo["camera"]  # the folder above the images
    assert seen[-1] == demo["camera"]
    other = tmp_path / "other"
    other.mkdir()
    assert camera.open_folder(str(other), str(other)) is None
    assert not camera.loaded and camera.path is None and seen[-1] is None


def test_the_save_dirs_camera_comes_first(demo, tmp_path):
    camera, _poses, _names = _session(demo)
    save = tmp_path / "save"
    save.mkdir()
    shutil.copy(demo["camera"], save / CAMERA_FILE)
    camera.open_folder(str(save), demo["images"])
    assert camera.path == str(save / CAMERA_FILE)
    assert camera.candidates[0] == str(save / CAMERA_FILE)


def test_a_bad_camera_file_is_reported_and_leaves_no_camera(demo, tmp_path):
    camera, _poses, _names = _session(demo)
    camera.load(demo["camera"])
    (tmp_path / CAMERA_FILE).write_text("{not json")
    failure = camera.open_folder(str(tmp_path), str(tmp_path))
    assert failure is not None and CAMERA_FILE in str(failure)
    assert not camera.loaded and camera.path is None
    with pytest.raises(AnnotationFileError) as err:
        camera.load(str(tmp_path / CAMERA_FILE))
    assert CAMERA_FILE in str(err.value) and not camera.loaded  # nothing changed


def test_the_end_effector_is_the_synced_pose_through_the_camera(demo):
    camera, poses, names = _session(demo)
    assert camera.effector_for(names[2]) is None  # no camera yet
    assert camera.describe(names[2]) is None
    camera.load(demo["camera"])
    t = (int(names[2].split(".")[0]) - START_NS) / 1e9
    want = demo_camera(480, 270).project(np.array([_effector_xyz(t)]))[0]
    assert camera.effector_for(names[2]) == pytest.approx(tuple(want), abs=0.5)
    assert camera.describe(names[2]).startswith("camera  end effector at (")
    assert camera.effector_for("not-an-image.jpg") is None
    assert camera.describe("not-an-image.jpg").endswith("(no pose within tolerance)")
    poses.set_track(None)
    assert camera.effector_for(names[2]) is None
    assert camera.describe(names[2]).endswith("(no poses loaded)")


def test_the_calibration_error_written_in_the_file_is_read(demo, tmp_path):
    camera, _poses, _names = _session(demo)
    camera.load(demo["camera"])
    doc = json.loads(open(demo["camera"]).read())
    doc["calibration"] = {"rms_px": 3.5}
    path = tmp_path / "calibrated.json"
    path.write_text(json.dumps(doc))
    camera.load(str(path))
    assert camera.rms_px == 3.5
    camera.clear()
    assert camera.rms_px is None and camera.camera is None
