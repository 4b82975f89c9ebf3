"""Calibrate the camera in the window: click the end effector in frames that have a synced pose;
the fit (DLT, robust to a wrong click) updates with every click and shows its RMS error and each
click's residual; bad clicks are removed; *Save* writes camera.json in the save dir and loads it.
The dock suggests frames whose poses are far apart, so 6-8 clicks span the workspace.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

import numpy as np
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

from ...camera import MIN_POINTS, CalibrationError, CalibrationResult, estimate_offset, fit_dlt
from ...camera_io import save_camera
from ...errors import AnnotationFileError
from ...sync import stamps_for_images
from ..canvas.camera_overlay import CAMERA_FILE, CLICK_COLOUR, EffectorMarker
from ..window_layout import scrolled

if TYPE_CHECKING:
    from ..main_window import MainWindow

SUGGESTED = 8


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


class CalibrationPanel(QWidget):
    def __init__(self, w: MainWindow) -> None:
        super().__init__()
        self.w = w
        self.clicks: dict[str, tuple[float, float]] = {}  # image -> end-effector pixel
        self.result: CalibrationResult | None = None
        self.active = False  # calibrating: canvas clicks are end-effector clicks
        # Where the open frame was clicked, on the canvas (the frame's own click only).
        self.click_marker = EffectorMarker(CLICK_COLOUR)
        self.click_marker.radius_px = 5.0
        self.click_marker.hide()
        w.scene.addItem(self.click_marker)
        w.doc.reset.connect(self.show_click)
        self.hint = QLabel("Click the end effector in frames with a pose (suggested below).")
        self.hint.setWordWrap(True)
        self.status = QLabel("No fit yet")
        self.points = QListWidget()
        self.points.setFocusPolicy(Qt.NoFocus)
        self.suggested = QListWidget()
        self.suggested.setFocusPolicy(Qt.NoFocus)
        self.suggested.itemActivated.connect(lambda item: w.open_image(item.text()))
        self.suggested.itemClicked.connect(lambda item: w.open_image(item.text()))
        remove, save = QPushButton("Remove click"), QPushButton("Save camera.json")
        offset = QPushButton("Estimate clock offset")
        offset.setToolTip("The image-to-pose clock offset that best explains the clicks; "
                          "applied to the pose dock")
        for button in (remove, save, offset):
            button.setFocusPolicy(Qt.NoFocus)
        remove.clicked.connect(self.remove_selected)
        save.clicked.connect(self.save)
        offset.clicked.connect(self.estimate_offset)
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

    # ---- clicking -------------------------------------------------------------------------
    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802 - Qt API
        """While calibrating, a left click on the canvas is an end-effector click."""
        if event.type() == QEvent.MouseButtonPress and isinstance(event, QMouseEvent) \
                and event.button() == Qt.LeftButton:
            pos = self.w.view.mapToScene(event.pos())
            self.add_click(self.w.current, pos.x(), pos.y())
            return True
        return False

    def add_click(self, name: str | None, u: float, v: float) -> None:
        if name is None or self.w.pose_panel.position_for(name) is None:
            self.w.statusBar().showMessage("This frame has no synced pose: click another", 5000)
            return
        self.clicks[name] = (u, v)
        self.refit()

    def remove_selected(self) -> None:
        for item in self.points.selectedItems():
            self.clicks.pop(item.data(Qt.UserRole), None)
        self.refit()

    def show_click(self) -> None:
        """The marker sits on the open frame's click while calibrating, else it is hidden."""
        point = self.clicks.get(self.w.current) if self.active and self.w.current else None
        if point is None:
            self.click_marker.hide()
            return
        self.click_marker.setPos(*point)
        self.click_marker.show()

    def _tick_suggested(self) -> None:
        """Suggested frames already clicked are ticked (the user sees what is left)."""
        for row in range(self.suggested.count()):
            item = self.suggested.item(row)
            item.setCheckState(Qt.Checked if item.text() in self.clicks else Qt.Unchecked)

    # ---- fitting --------------------------------------------------------------------------
    def refit(self) -> None:
        names = [n for n in self.w.dataset.images if n in self.clicks] if self.w.dataset else []
        poses = [self.w.pose_panel.position_for(n) for n in names]
        keep = [i for i, p in enumerate(poses) if p is not None]
        names = [names[i] for i in keep]
        self.result = None
        if len(names) >= MIN_POINTS:
            xyz = np.array([[poses[i].x, poses[i].y, poses[i].z] for i in keep])
            uv = np.array([self.clicks[n] for n in names])
            try:
                self.result = fit_dlt(xyz, uv)
                self.status.setText(f"{self.result.n_inliers} of {len(names)} clicks agree: "
                                    f"RMS {self.result.rms_px:.2f} px")
            except CalibrationError as exc:
                self.status.setText(f"No camera yet: {exc}")
        else:
            self.status.setText(f"{len(names)} click(s); {MIN_POINTS} or more are needed")
        self.points.clear()
        for i, name in enumerate(names):
            u, v = self.clicks[name]
            verdict = ""  # first, so a narrow dock elides the file name, not the verdict
            if self.result is not None:
                r = self.result.residuals_px[i]
                verdict = f"{r:.1f} px" + ("" if self.result.inliers[i] else " outlier") + "  "
            item = QListWidgetItem(f"{verdict}{name}  ({u:.0f}, {v:.0f})")
            item.setToolTip(f"{name}: clicked at ({u:.1f}, {v:.1f})"
                            + (f", {verdict.strip()}" if verdict else ""))
            item.setData(Qt.UserRole, name)
            self.points.addItem(item)
        self._tick_suggested()
        self.show_click()

    def estimate_offset(self) -> float | None:
        """Search the clock offset minimising the reprojection error of the clicks (the track
        interpolated), and apply it to the pose dock, which re-syncs every image."""
        session = self.w.pose_panel.session
        names = [n for n in session.names if n in self.clicks]
        if session.track is None or len(names) < MIN_POINTS:
            self.status.setText(f"The offset needs a pose file and {MIN_POINTS} or more clicks")
            return None
        stamps, known = stamps_for_images(names)
        names = [n for n, ok in zip(names, known, strict=True) if ok]
        stamps = stamps[known]
        try:
            found = estimate_offset(session.track, stamps,
                                    np.array([self.clicks[n] for n in names]))
        except CalibrationError as exc:
            self.status.setText(f"No offset: {exc}")
            return None
        panel = self.w.pose_panel
        panel.interpolate.setChecked(True)
        panel.offset.setValue(found.offset_ms)  # the clicks' stamps had no offset applied
        self.refit()
        self.status.setText(self.status.text() + f"; clock offset {panel.offset.value():+.1f} ms"
                            f" applied (RMS {found.rms_px:.2f} px there)")
        return found.offset_ms

    def suggest(self) -> None:
        session = self.w.pose_panel.session
        self.suggested.clear()
        if session.result is None:
            self.hint.setText("Load the robot poses first (File → Load Robot Poses…).")
            return
        for name in spread_frames(session.names, np.asarray(session.result.xyz)):
            item = QListWidgetItem(name)
            item.setFlags(Qt.ItemIsEnabled | Qt.ItemIsSelectable)  # ticked by clicks, not by hand
            self.suggested.addItem(item)
        self._tick_suggested()

    def save(self) -> str | None:
        if self.result is None or self.w.dataset is None:
            self.w.statusBar().showMessage("Nothing to save: the fit needs 6 or more clicks",
                                           5000)
            return None
        path = os.path.join(self.w.dataset.save_dir, CAMERA_FILE)
        if os.path.lexists(path) and QMessageBox.question(
                self.w, "Replace camera.json?",
                f"{path} already holds a camera (maybe another calibration); replace it with "
                f"this fit (RMS {self.result.rms_px:.2f} px)?",
                QMessageBox.Yes | QMessageBox.No, QMessageBox.No) != QMessageBox.Yes:
            self.w.statusBar().showMessage(f"Not saved: {path} kept as it was", 6000)
            return None
        ann = self.w.doc.ann
        if ann is not None and self.result.camera.image_size is None:
            self.result.camera.image_size = (ann.width, ann.height)  # the frames it was fit on
        try:
            save_camera(self.result.camera, path, self.result)
            self.w.camera.load(path)
        except AnnotationFileError as exc:
            self.w.report_error("Camera not saved", str(exc))
            return None
        self.w.statusBar().showMessage(f"Saved {path} (RMS {self.result.rms_px:.2f} px)", 6000)
        return path


def install(w: MainWindow) -> CalibrationPanel:
    """The Calibration dock (hidden) and its checkable File-menu action: on, canvas clicks
    are end-effector clicks; off, the canvas edits again."""
    panel = CalibrationPanel(w)
    dock = QDockWidget("Calibration", w)
    dock.setObjectName("calibration_dock")
    dock.setWidget(scrolled(panel))  # its lists never grow the window past the screen
    w.addDockWidget(Qt.RightDockWidgetArea, dock)
    w.tabifyDockWidget(w.pose_dock, dock)
    dock.hide()
    action = QAction("&Calibrate Camera (click the end effector)", w, checkable=True)

    def toggled(on: bool) -> None:
        viewport = w.view.viewport()
        panel.active = on
        panel.show_click()
        if on:
            dock.show()
            dock.raise_()
            panel.suggest()
            viewport.installEventFilter(panel)
            viewport.setCursor(Qt.CrossCursor)
        else:
            viewport.removeEventFilter(panel)
            viewport.unsetCursor()

    action.toggled.connect(toggled)
    w.acts.menu("file").insertAction(w.acts.save, action)
    w.acts.calibrate = action
    w.calibration_dock = dock
    return panel
