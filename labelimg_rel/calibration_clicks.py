"""Calibrating a camera by clicks, as a plain object: the end-effector pixel clicked in each frame
with a synced pose, and the camera fitted to them (DLT, robust to a wrong click) after every
change. The Calibration dock shows this state and the canvas marks the open frame's click; the
fit and its wording are tested here without a window.
"""

from __future__ import annotations

import os

import numpy as np

from .camera import (
    MIN_POINTS,
    CalibrationError,
    CalibrationResult,
    OffsetResult,
    estimate_offset,
    fit_dlt,
)
from .observed import Observed
from .pose_session import PoseSession
from .sync import stamps_for_images

SUGGESTED = 8
Pixel = tuple[float, float]


def spread_frames(names: list[str], xyz: np.ndarray, k: int = SUGGESTED) -> list[str]:
    """``k`` frames whose positions are far apart (farthest-point sampling): clicks there span
    the workspace, which a camera fit needs (one line or plane of positions gives none)."""
    ok = np.isfinite(xyz).all(axis=1)
    pts, ids = xyz[ok], [n for n, good in zip(names, ok, strict=True) if good]
    if not len(ids):
        return []
    chosen = [int(np.argmax(np.linalg.norm(pts - pts.mean(axis=0), axis=1)))]
    dist = np.linalg.norm(pts - pts[chosen[0]], axis=1)
    while len(chosen) < min(k, len(ids)):
        nxt = int(np.argmax(dist))
        chosen.append(nxt)
        dist = np.minimum(dist, np.linalg.norm(pts - pts[nxt], axis=1))
    return sorted((ids[i] for i in chosen), key=names.index)


class CalibrationClicks(Observed):
    """Clicks by image name (in click order, for :meth:`undo`) and the fit over them.

    ``fitted`` lists the clicked frames the fit used, in image order; row ``i`` of the result's
    residuals and inliers is ``fitted[i]``. Observers are called after every refit.
    """

    def __init__(self, poses: PoseSession) -> None:
        super().__init__()
        self.poses = poses
        self.clicks: dict[str, Pixel] = {}
        self.result: CalibrationResult | None = None
        self.fitted: list[str] = []
        self.summary = "No fit yet"
        self.folder: str | None = None  # the image folder the clicks were made in

    def open_folder(self, image_dir: str) -> None:
        """Another folder opened: its frames are not the ones clicked (names may even repeat,
        e.g. 000001.png in every folder), so the clicks and the fit are dropped. The same
        folder opened again keeps them."""
        folder = os.path.realpath(image_dir)
        if folder == self.folder:
            return
        self.folder = folder
        if self.clicks or self.result is not None:
            self.clear()

    # ---- changing -------------------------------------------------------------------------
    def add(self, name: str | None, u: float, v: float) -> bool:
        """The end effector clicked at (u, v) in ``name``; False (nothing kept) when the frame
        has no synced pose. A second click on a frame replaces its first."""
        if name is None or self.poses.position_for(name) is None:
            return False
        self.clicks.pop(name, None)  # to the end: the latest click is undone first
        self.clicks[name] = (u, v)
        self.refit()
        return True

    def undo(self) -> str | None:
        """Remove the latest click; its frame's name, or None when there was none."""
        if not self.clicks:
            return None
        name = next(reversed(self.clicks))
        del self.clicks[name]
        self.refit()
        return name

    def remove(self, names: list[str]) -> None:
        for name in names:
            self.clicks.pop(name, None)
        self.refit()

    def clear(self) -> None:
        self.clicks.clear()
        self.refit()

    # ---- fitting --------------------------------------------------------------------------
    def refit(self) -> None:
        """Fit the camera to every click whose frame has a synced pose (6 or more needed)."""
        names = [n for n in self.poses.names if n in self.clicks]
        positions = [self.poses.position_for(n) for n in names]
        used = [(n, p) for n, p in zip(names, positions, strict=True) if p is not None]
        self.fitted = [n for n, _p in used]
        self.result = None
        if len(used) >= MIN_POINTS:
            xyz = np.array([[p.x, p.y, p.z] for _n, p in used])
            uv = np.array([self.clicks[n] for n in self.fitted])
            try:
                self.result = fit_dlt(xyz, uv)
                self.summary = (f"{self.result.n_inliers} of {len(used)} clicks agree: "
                                f"RMS {self.result.rms_px:.2f} px")
            except CalibrationError as exc:
                self.summary = f"No camera yet: {exc}"
        else:
            self.summary = f"{len(used)} click(s); {MIN_POINTS} or more are needed"
        self._notify()

    def verdict(self, i: int) -> str:
        """``fitted[i]``'s residual ("3.1 px", "41.0 px outlier"), or "" without a fit."""
        if self.result is None:
            return ""
        r = self.result.residuals_px[i]
        return f"{r:.1f} px" + ("" if self.result.inliers[i] else " outlier")

    def offset_blocker(self) -> str | None:
        """Why the clock offset cannot be estimated yet, or None."""
        if self.poses.track is None or \
                sum(1 for n in self.poses.names if n in self.clicks) < MIN_POINTS:
            return f"The offset needs a pose file and {MIN_POINTS} or more clicks"
        return None

    def estimate_offset(self) -> OffsetResult:
        """The image-to-pose clock offset that best explains the clicks (the track
        interpolated). Raises CalibrationError, with :meth:`offset_blocker`'s reason too."""
        blocker, track = self.offset_blocker(), self.poses.track
        if blocker is not None or track is None:
            raise CalibrationError(blocker or "no pose file")
        names = [n for n in self.poses.names if n in self.clicks]
        stamps, known = stamps_for_images(names)
        names = [n for n, ok in zip(names, known, strict=True) if ok]
        return estimate_offset(track, stamps[known], np.array([self.clicks[n] for n in names]))

    def suggested(self, k: int = SUGGESTED) -> list[str] | None:
        """Frames to click (poses far apart), or None before any poses are synced."""
        if self.poses.result is None:
            return None
        return spread_frames(self.poses.names, np.asarray(self.poses.result.xyz), k)
