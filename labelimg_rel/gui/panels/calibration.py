"""Calibrate the camera in the window: click the end effector in frames that have a synced pose;
the fit (DLT, robust to a wrong click) updates with every click and shows its RMS error and each
click's residual; bad clicks are removed; *Save* writes camera.json in the save dir and loads it.
The dock suggests frames whose poses are far apart, so 6-8 clicks span the workspace.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from PyQt5 import sip
from PyQt5.QtCore import QEvent, QObject, Qt
from PyQt5.QtGui import QMouseEvent
from PyQt5.QtWidgets import (
    QAction,
    QDockWidget,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMessageBox,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

from ...calibration_clicks import CalibrationClicks
from ...camera import CalibrationError, CalibrationResult
from ...camera_io import save_camera
from ...camera_session import CAMERA_FILE, CameraSession
from ...errors import AnnotationFileError
from ..canvas.camera_overlay import CLICK_COLOUR, EffectorMarker
from ..canvas.scene import AnnotationScene
from ..canvas.view import CanvasView
from ..document import AnnotationDocument
from ..reporting import Reporter
from ..window_layout import scrolled


class CalibrationPanel(QWidget):
    """The Calibration dock's contents over :class:`CalibrationClicks`; offers the dock
    (:attr:`dock`) and the checkable File-menu action (:attr:`action`) for the window to place.
    On, canvas clicks are end-effector clicks; off, the canvas edits again."""

    def __init__(self, clicks: CalibrationClicks, camera: CameraSession,
                 doc: AnnotationDocument, scene: AnnotationScene, view: CanvasView,
                 report: Reporter, open_image: Callable[[str], object],
                 save_dir: Callable[[], str | None], use_offset: Callable[[float], float],
                 parent: QWidget | None = None) -> None:
        super().__init__()
        self.model, self.camera, self.doc, self.view = clicks, camera, doc, view
        self.scene = scene  # W pressed while calibrating: the drag draws the box it promised
        self.report, self.save_dir, self.use_offset = report, save_dir, use_offset
        self.active = False  # calibrating: canvas clicks are end-effector clicks
        # Where the open frame was clicked, on the canvas (the frame's own click only).
        self.click_marker = EffectorMarker(CLICK_COLOUR)
        self.click_marker.radius_px = 5.0
        self.click_marker.hide()
        scene.addItem(self.click_marker)
        doc.reset.connect(self.show_click)
        self.hint = QLabel("Click the end effector in frames with a pose (suggested below).")
        self.hint.setWordWrap(True)
        self.status = QLabel(clicks.summary)
        self.status.setWordWrap(True)
        camera.observe(self._show_status)
        self._show_status()
        self.points = QListWidget()
        self.points.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.suggested = QListWidget()
        self.suggested.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.open_image = open_image
        self.suggested.itemActivated.connect(self._open_suggested)
        self.suggested.itemClicked.connect(self._open_suggested)
        remove, save = QPushButton("Remove click"), QPushButton("Save camera.json")
        offset = QPushButton("Estimate clock offset")
        offset.setToolTip("The image-to-pose clock offset that best explains the clicks; "
                          "applied to the pose dock")
        for button in (remove, save, offset):
            button.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        remove.clicked.connect(self.remove_selected)
        save.clicked.connect(self._save_clicked)
        offset.clicked.connect(self._offset_clicked)
        buttons = QHBoxLayout()
        buttons.addWidget(remove)
        buttons.addWidget(save)
        layout = QVBoxLayout(self)
        for widget in (self.hint, self.status, QLabel("Clicks"), self.points):
            layout.addWidget(widget)
        layout.addLayout(buttons)
        layout.addWidget(offset)
        layout.addWidget(QLabel("Suggested frames (poses far apart)"))
        layout.addWidget(self.suggested)
        clicks.observe(self._show_fit)
        self.dock = QDockWidget("Calibration", parent)
        self.dock.setObjectName("calibration_dock")
        self.dock.setWidget(scrolled(self))  # its lists never grow the window past the screen
        self.action = QAction("&Calibrate Camera (click the end effector)", self)
        self.action.setCheckable(True)
        self.action.toggled.connect(self.set_active)
        # Closing the dock ends calibrating: left on, every canvas click went on being taken
        # for an end-effector click with nothing on screen saying so.
        shown_action = self.dock.toggleViewAction()
        assert shown_action is not None  # Qt makes it with the dock
        shown_action.toggled.connect(self._dock_shown)

    # The clicks and the fit, as tests and scripts read them.
    @property
    def clicks(self) -> dict[str, tuple[float, float]]:
        return self.model.clicks

    @property
    def result(self) -> CalibrationResult | None:
        return self.model.result

    def set_active(self, on: bool) -> None:
        """Calibrating on: the dock shows with its suggested frames and canvas clicks are
        end-effector clicks; off: the canvas edits again."""
        viewport = self.view.viewport()
        assert viewport is not None
        self.active = on
        self.show_click()
        if on:
            self.dock.show()
            self.dock.raise_()
            self.suggest()
            viewport.installEventFilter(self)
            viewport.setCursor(Qt.CursorShape.CrossCursor)
        else:
            viewport.removeEventFilter(self)
            viewport.unsetCursor()

    def _dock_shown(self, shown: bool) -> None:
        """The user closed the dock: calibrating ends (not as the window is torn down)."""
        host = self.dock.window()
        if not shown and self.active and not sip.isdeleted(self.click_marker) \
                and host is not None and host.isVisible():
            self.action.setChecked(False)

    # ---- clicking -------------------------------------------------------------------------
    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        """While calibrating, a left click on the canvas is an end-effector click."""
        if isinstance(event, QMouseEvent) and event.type() == QEvent.Type.MouseButtonPress \
                and event.button() == Qt.MouseButton.LeftButton and not self.scene.drawing:
            pos = self.view.mapToScene(event.pos())
            self.add_click(self.doc.name or None, pos.x(), pos.y())
            return True
        return False

    def _open_suggested(self, item: QListWidgetItem) -> None:
        self.open_image(item.text())

    def _save_clicked(self) -> None:
        self.save()

    def _offset_clicked(self) -> None:
        self.estimate_offset()

    def add_click(self, name: str | None, u: float, v: float) -> None:
        if not self.model.add(name, u, v):
            self.report.message("This frame has no synced pose: click another", 5000)

    def remove_selected(self) -> None:
        self.model.remove([item.data(Qt.ItemDataRole.UserRole)
                           for item in self.points.selectedItems()])

    def refit(self) -> None:
        self.model.refit()

    def show_click(self) -> None:
        """The marker sits on the open frame's click while calibrating, else it is hidden."""
        name = self.doc.name
        point = self.model.clicks.get(name) if self.active and name else None
        if point is None:
            self.click_marker.hide()
            return
        self.click_marker.setPos(*point)
        self.click_marker.show()

    def _tick_suggested(self) -> None:
        """Suggested frames already clicked are ticked (the user sees what is left)."""
        for row in range(self.suggested.count()):
            item = self.suggested.item(row)
            if item is not None:
                item.setCheckState(Qt.CheckState.Checked if item.text() in self.model.clicks
                                   else Qt.CheckState.Unchecked)

    # ---- the fit --------------------------------------------------------------------------
    def _show_status(self) -> None:
        """The fit of this session's clicks; before any, the camera in use ("No fit yet" read
        as if the overlay had no camera while camera.json drew it)."""
        text = self.model.summary
        camera = self.camera
        if self.model.result is None and camera.path is not None:
            rms = f", RMS {camera.rms_px:.1f} px" if camera.rms_px is not None else ""
            text = (f"In use: {os.path.basename(camera.path)}{rms}. Click the end effector "
                    "to fit it again.")
        self.status.setText(text)

    def _show_fit(self) -> None:
        model = self.model
        self._show_status()
        self.points.clear()
        for i, name in enumerate(model.fitted):
            u, v = model.clicks[name]
            verdict = model.verdict(i)  # first, so a narrow dock elides the name, not this
            item = QListWidgetItem(f"{verdict}  {name}  ({u:.0f}, {v:.0f})" if verdict
                                   else f"{name}  ({u:.0f}, {v:.0f})")
            item.setToolTip(f"{name}: clicked at ({u:.1f}, {v:.1f})"
                            + (f", {verdict}" if verdict else ""))
            item.setData(Qt.ItemDataRole.UserRole, name)
            self.points.addItem(item)
        self._tick_suggested()
        self.show_click()

    def estimate_offset(self) -> float | None:
        """Search the clock offset minimising the reprojection error of the clicks (the track
        interpolated), and apply it to the pose dock, which re-syncs every image."""
        blocker = self.model.offset_blocker()
        if blocker is not None:
            self.status.setText(blocker)
            return None
        try:
            found = self.model.estimate_offset()
        except CalibrationError as exc:
            self.status.setText(f"No offset: {exc}")
            return None
        applied = self.use_offset(found.offset_ms)  # the clicks' stamps had no offset applied
        self.model.refit()
        self.status.setText(self.status.text() + f"; clock offset {applied:+.1f} ms"
                            f" applied (RMS {found.rms_px:.2f} px there)")
        return found.offset_ms

    def suggest(self) -> None:
        self.suggested.clear()
        frames = self.model.suggested()
        if frames is None:
            self.hint.setText("Load the robot poses first (File → Load Robot Poses…).")
            return
        for name in frames:
            item = QListWidgetItem(name)
            # Ticked by clicks, not by hand.
            item.setFlags(Qt.ItemFlags(Qt.ItemFlag.ItemIsEnabled) | Qt.ItemFlag.ItemIsSelectable)
            self.suggested.addItem(item)
        self._tick_suggested()

    def save(self) -> str | None:
        result, save_dir = self.model.result, self.save_dir()
        if result is None or save_dir is None:
            self.report.message("Nothing to save: the fit needs 6 or more clicks", 5000)
            return None
        path = os.path.join(save_dir, CAMERA_FILE)
        yes, no = QMessageBox.StandardButton.Yes, QMessageBox.StandardButton.No
        if os.path.lexists(path) and QMessageBox.question(
                self.window(), "Replace camera.json?",
                f"{path} already holds a camera (maybe another calibration); replace it with "
                f"this fit (RMS {result.rms_px:.2f} px)?",
                QMessageBox.StandardButtons(yes) | no, no) != yes:
            self.report.message(f"Not saved: {path} kept as it was", 6000)
            return None
        ann = self.doc.ann
        if ann is not None and result.camera.image_size is None:
            result.camera.image_size = (ann.width, ann.height)  # the frames it was fit on
        try:
            save_camera(result.camera, path, result)
            self.camera.load(path)  # in use at once: the overlay follows the session
        except AnnotationFileError as exc:
            self.report.error("Camera not saved", str(exc))
            return None
        self.report.message(f"Saved {path} (RMS {result.rms_px:.2f} px)", 6000)
        return path
