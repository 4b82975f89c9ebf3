"""The robot's position on the image: with a camera (``camera.json`` or camera_info + transform)
and synced poses, each frame shows the projected end effector as a cross in a circle, so a
reviewer sees at once whether pose and image agree, and G places the robot at that point instead
of its box centre (the arm's box centre is not where it acts)."""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from PyQt5.QtCore import QPointF, QRectF, Qt
from PyQt5.QtGui import QColor, QPainter, QPen
from PyQt5.QtWidgets import QAction, QFileDialog, QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from ...camera import Camera
from ...camera_io import load_camera
from ...errors import AnnotationFileError

if TYPE_CHECKING:
    from ..main_window import MainWindow

CAMERA_FILE = "camera.json"
MARKER_COLOUR = QColor(0, 220, 255)
CLICK_COLOUR = QColor(255, 60, 200)  # a calibration click: apart from the projection's cyan


class EffectorMarker(QGraphicsItem):
    """A cross and a circle whose radius is the camera's calibration error (at least 8 px on
    screen), drawn above boxes and arrows; in ``colour`` (a calibration click's marker is
    magenta, so the click and the fitted projection can be told apart)."""

    def __init__(self, colour: QColor = MARKER_COLOUR) -> None:
        super().__init__()
        self.colour = colour
        self.radius_px = 8.0
        self.setFlag(QGraphicsItem.ItemIgnoresTransformations)
        self.setZValue(1000)
        self.setAcceptedMouseButtons(Qt.NoButton)

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt API
        r = self.radius_px + 12
        return QRectF(-r, -r, 2 * r, 2 * r)

    def paint(self, painter: QPainter, _option: QStyleOptionGraphicsItem,
              _widget: QWidget | None = None) -> None:
        r = self.radius_px
        for colour, width in ((QColor(0, 0, 0, 200), 5), (self.colour, 2)):  # a halo first
            pen = QPen(colour, width)
            painter.setPen(pen)
            painter.drawEllipse(QPointF(0, 0), r, r)
            painter.drawLine(QPointF(-r - 8, 0), QPointF(r + 8, 0))
            painter.drawLine(QPointF(0, -r - 8), QPointF(0, r + 8))


class CameraOverlay:
    def __init__(self, w: MainWindow) -> None:
        self.w = w
        self.camera: Camera | None = None
        self.path: str | None = None
        self.marker = EffectorMarker()
        self.marker.hide()
        w.scene.addItem(self.marker)
        self.action = QAction("Load &Camera…", w)
        self.action.triggered.connect(self.choose)
        self.changed: list[Callable[[], None]] = []  # called when the camera (file) changes
        w.editor.effector = self.effector_for_current

    # ---- loading --------------------------------------------------------------------------
    def candidates(self) -> list[str]:
        """Where a folder's camera.json is looked for: the save dir, the image folder, and the
        folder above the images (the demo's layout)."""
        ds = self.w.dataset
        if ds is None:
            return []
        dirs = [ds.save_dir, ds.image_dir, os.path.dirname(os.path.abspath(ds.image_dir))]
        return [os.path.join(d, CAMERA_FILE) for d in dict.fromkeys(dirs)]

    def autoload(self) -> None:
        """On opening a folder: its own camera.json if there is one, else none (a camera of
        another folder never carries over)."""
        self.camera = self.path = None
        for path in self.candidates():
            if os.path.isfile(path):
                try:
                    self.load(path)
                except AnnotationFileError as exc:
                    self.w.statusBar().showMessage(f"Camera not loaded: {exc}", 8000)
                break
        self.update()
        self._changed()

    def load(self, path: str) -> Camera:
        self.camera, self.path = load_camera(path), path
        rms = _calibration_rms(path)
        self.marker.radius_px = max(8.0, rms or 0.0)
        self.update()
        self._changed()
        return self.camera

    def _changed(self) -> None:
        for callback in self.changed:
            callback()

    def choose(self) -> None:
        start = self.path or (self.candidates() or [""])[0]
        path, _ = QFileDialog.getOpenFileName(self.w, "Load camera", start,
                                              "Camera files (*.json *.yaml *.yml);;All files (*)")
        if path:
            try:
                self.load(path)
            except AnnotationFileError as exc:
                self.w.report_error("Cannot load the camera", str(exc))
                return
            self.w.statusBar().showMessage(f"Camera {os.path.basename(path)} loaded", 5000)

    # ---- showing --------------------------------------------------------------------------
    def effector_for_current(self) -> tuple[float, float] | None:
        return self.effector_for(self.w.current)

    def effector_for(self, name: str | None) -> tuple[float, float] | None:
        """The end effector's pixel in image ``name``: its synced pose through the camera."""
        if self.camera is None or name is None:
            return None
        pose = self.w.pose_panel.position_for(name)
        if pose is None:
            return None
        uv = self.camera.project(np.array([[pose.x, pose.y, pose.z]]))[0]
        return (float(uv[0]), float(uv[1])) if np.isfinite(uv).all() else None

    def update(self) -> None:
        point = self.effector_for_current()
        if point is None:
            self.marker.hide()
            return
        self.marker.setPos(QPointF(*point))
        self.marker.show()

    def overlay_line(self) -> str | None:
        point = self.effector_for_current()
        if self.camera is None:
            return None
        if point is None and self.w.pose_panel.track is None:
            return "camera  no projected end effector (no poses loaded)"
        if point is None:
            return "camera  no projected end effector (no pose within tolerance)"
        return f"camera  end effector at ({point[0]:.0f}, {point[1]:.0f}) px"


def _calibration_rms(path: str) -> float | None:
    import json

    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
        rms = doc.get("calibration", {}).get("rms_px") if isinstance(doc, dict) else None
        return float(rms) if isinstance(rms, (int, float)) else None
    except (OSError, ValueError, AttributeError):
        return None


def install(w: MainWindow) -> CameraOverlay:
    """The overlay, its File-menu action and its updates on image, pose and folder changes."""
    overlay = CameraOverlay(w)
    w.acts.menu("file").insertAction(w.acts.save, overlay.action)
    w.acts.camera = overlay.action
    w.pose_panel.synced.connect(overlay.update)
    w.doc.reset.connect(overlay.update)
    return overlay
