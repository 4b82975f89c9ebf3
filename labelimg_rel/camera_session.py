"""The camera of the open folder as a plain object: the camera model, the file it came from, and
where the end effector is in an image (its synced pose projected through the camera).

The canvas marker, carry-forward, G, the review, calibration, the export and the status bar all
read this one state; observers hear of every load and clear, so none of them keeps a copy.
"""

from __future__ import annotations

import json
import os

import numpy as np

from .camera import Camera
from .camera_io import load_camera
from .errors import AnnotationFileError
from .observed import Observed
from .pose_session import PoseSession

CAMERA_FILE = "camera.json"


def calibration_rms(path: str) -> float | None:
    """The RMS error a calibration wrote into its camera.json, if any (other files: None)."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
        rms = doc.get("calibration", {}).get("rms_px") if isinstance(doc, dict) else None
        return float(rms) if isinstance(rms, (int, float)) else None
    except (OSError, ValueError, AttributeError):
        return None


class CameraSession(Observed):
    """The camera in use (or none) with its source file, for the images of ``poses``."""

    def __init__(self, poses: PoseSession) -> None:
        super().__init__()
        self.poses = poses
        self.camera: Camera | None = None
        self.path: str | None = None
        self.rms_px: float | None = None  # the calibration's error, when the file says it
        self.candidates: list[str] = []  # where the open folder's camera.json is looked for

    @property
    def loaded(self) -> bool:
        return self.camera is not None

    # ---- changing -------------------------------------------------------------------------
    def load(self, path: str) -> Camera:
        """Use the camera in ``path``; a bad file raises AnnotationFileError and changes
        nothing."""
        camera = load_camera(path)
        self.camera, self.path, self.rms_px = camera, path, calibration_rms(path)
        self._notify()
        return camera

    def clear(self) -> None:
        self.camera = self.path = self.rms_px = None
        self._notify()

    def open_folder(self, save_dir: str, image_dir: str) -> AnnotationFileError | None:
        """A folder was opened: its own camera.json (in the save dir, the image folder or the
        folder above the images, the demo's layout) if there is one, else none: a camera of
        another folder never carries over. Returns why the file found did not load."""
        dirs = [save_dir, image_dir, os.path.dirname(os.path.abspath(image_dir))]
        self.candidates = [os.path.join(d, CAMERA_FILE) for d in dict.fromkeys(dirs)]
        self.camera = self.path = self.rms_px = None
        failure = None
        for path in self.candidates:
            if os.path.isfile(path):
                try:
                    self.load(path)
                except AnnotationFileError as exc:
                    failure = exc
                break
        self._notify()
        return failure

    # ---- reading --------------------------------------------------------------------------
    def effector_for(self, name: str | None) -> tuple[float, float] | None:
        """The end effector's pixel in image ``name``, or None (no camera, no synced pose,
        behind the camera)."""
        if self.camera is None or name is None:
            return None
        pose = self.poses.position_for(name)
        if pose is None:
            return None
        uv = self.camera.project(np.array([[pose.x, pose.y, pose.z]]))[0]
        return (float(uv[0]), float(uv[1])) if np.isfinite(uv).all() else None

    def describe(self, name: str | None) -> str | None:
        """The canvas overlay's camera line for image ``name`` (None without a camera)."""
        if self.camera is None:
            return None
        point = self.effector_for(name)
        if point is None and self.poses.track is None:
            return "camera  no projected end effector (no poses loaded)"
        if point is None:
            return "camera  no projected end effector (no pose within tolerance)"
        return f"camera  end effector at ({point[0]:.0f}, {point[1]:.0f}) px"
