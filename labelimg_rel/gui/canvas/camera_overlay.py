"""The robot's position on the image: with a camera (``camera.json`` or camera_info + transform)
and synced poses, each frame shows the projected end effector as a cross in a circle, so a
reviewer sees at once whether pose and image agree, and G places the robot at that point instead
of its box centre (the arm's box centre is not where it acts)."""

from __future__ import annotations

import os

from PyQt5.QtCore import QObject, QPointF, QRectF, Qt
from PyQt5.QtGui import QColor, QPainter, QPen
from PyQt5.QtWidgets import QAction, QFileDialog, QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from ...camera import Camera
from ...camera_session import CameraSession
from ...errors import AnnotationFileError
from ..document import AnnotationDocument
from ..reporting import Reporter
from .scene import AnnotationScene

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
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIgnoresTransformations)
        self.setZValue(1000)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt API
        r = self.radius_px + 12
        return QRectF(-r, -r, 2 * r, 2 * r)

    def paint(self, painter: QPainter | None, _option: QStyleOptionGraphicsItem | None,
              _widget: QWidget | None = None) -> None:
        assert painter is not None
        r = self.radius_px
        for colour, width in ((QColor(0, 0, 0, 200), 5), (self.colour, 2)):  # a halo first
            pen = QPen(colour, width)
            painter.setPen(pen)
            painter.drawEllipse(QPointF(0, 0), r, r)
            painter.drawLine(QPointF(-r - 8, 0), QPointF(r + 8, 0))
            painter.drawLine(QPointF(0, -r - 8), QPointF(0, r + 8))


class CameraOverlay(QObject):
    """Shows :class:`~labelimg_rel.camera_session.CameraSession`'s end effector on the canvas
    and offers File → Load Camera… (:attr:`action`) for the window to place."""

    def __init__(self, session: CameraSession, doc: AnnotationDocument, scene: AnnotationScene,
                 report: Reporter, dialog_parent: QWidget | None = None) -> None:
        super().__init__(dialog_parent)
        self.session, self.doc, self.report = session, doc, report
        self.dialog_parent = dialog_parent
        self.marker = EffectorMarker()
        self.marker.hide()
        scene.addItem(self.marker)
        self.action = QAction("Load &Camera…", self)
        self.action.triggered.connect(self.choose)
        session.observe(self._session_changed)
        doc.reset.connect(self.update)

    # The camera in use and its file, as the status bar, the export and tests read them.
    @property
    def camera(self) -> Camera | None:
        return self.session.camera

    @property
    def path(self) -> str | None:
        return self.session.path

    # ---- loading --------------------------------------------------------------------------
    def open_folder(self, save_dir: str, image_dir: str) -> None:
        """On opening a folder: its own camera.json if there is one, else none."""
        failure = self.session.open_folder(save_dir, image_dir)
        if failure is not None:
            self.report.message(f"Camera not loaded: {failure}", 8000)

    def choose(self) -> None:
        start = self.session.path or (self.session.candidates or [""])[0]
        path, _ = QFileDialog.getOpenFileName(self.dialog_parent, "Load camera", start,
                                              "Camera files (*.json *.yaml *.yml);;All files (*)")
        if path:
            try:
                self.session.load(path)
            except AnnotationFileError as exc:
                self.report.error("Cannot load the camera", str(exc))
                return
            self.report.message(f"Camera {os.path.basename(path)} loaded", 5000)

    # ---- showing --------------------------------------------------------------------------
    def _session_changed(self) -> None:
        self.marker.radius_px = max(8.0, self.session.rms_px or 0.0)
        self.update()

    def effector_for_current(self) -> tuple[float, float] | None:
        return self.session.effector_for(self.doc.name or None)

    def update(self) -> None:
        """Follow the open image, its synced pose and the camera."""
        point = self.effector_for_current()
        if point is None:
            self.marker.hide()
            return
        self.marker.setPos(QPointF(*point))
        self.marker.show()

    def overlay_line(self) -> str | None:
        return self.session.describe(self.doc.name or None)
