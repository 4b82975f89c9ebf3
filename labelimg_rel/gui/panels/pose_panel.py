"""The pose dock: the robot end-effector position synced to the current image, and sync settings.

The dock is a view and an editor of ``session`` (a Qt-free PoseSession): its spin boxes change the
session's tolerance, offset and interpolation, and the window saves and exports from the same
session, so what the dock shows is what gets written.
"""

from __future__ import annotations

import os

from PyQt5.QtCore import Qt, pyqtSignal
from PyQt5.QtWidgets import (
    QApplication,
    QCheckBox,
    QDoubleSpinBox,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QProgressDialog,
    QWidget,
)

from ...errors import ChoiceNeeded
from ...formats.pose_sources import is_bag, load_pose_source
from ...formats.rosbag_io import ReadCancelled
from ...model import RobotPosition
from ...pose_session import PoseSession
from ...pose_track import PoseTrack
from ...sync import DEFAULT_TOLERANCE_MS, MAX_GAP_PERIODS, SyncResult
from .bag_picker import ask_bag_pick

NO_POSES = "none: File → Load Robot Poses…"

class PosePanel(QWidget):
    synced = pyqtSignal()  # the match of every image may have changed

    def __init__(self, session: PoseSession | None = None) -> None:
        super().__init__()
        self.session = session or PoseSession()
        self.picked: dict[str, str] = {}  # the bag topic/frame of the last load ({} for a file)
        # Why the last pose file asked for is not loaded (None: loaded, or none asked for): the
        # canvas says "no poses loaded" with it, never "no pose within tolerance".
        self.load_error: str | None = None
        self.values = {k: QLabel("–") for k in ("x", "y", "z", "stamp", "dt", "source",
                                                   "summary")}
        self.values["source"].setWordWrap(True)
        self.values["source"].setText(NO_POSES)  # a column of dashes said nothing of how
        self.values["summary"].setWordWrap(True)
        self.tolerance = QDoubleSpinBox()
        self.tolerance.setRange(0.1, 10_000)
        self.tolerance.setValue(DEFAULT_TOLERANCE_MS)
        self.tolerance.setSuffix(" ms")
        self.offset = QDoubleSpinBox()
        self.offset.setRange(-1e7, 1e7)
        self.offset.setSuffix(" ms")
        self.interpolate = QCheckBox("Interpolate between poses")
        # What each sync option does, as the commands' --help says it (one rule for both).
        self.tolerance.setToolTip("Largest image-to-pose time gap for the nearest pose; an "
                                  "image with no pose that near is unmatched (--tolerance-ms)")
        self.offset.setToolTip("Clock offset added to every image time before matching "
                               "(--offset-ms)")
        self.interpolate.setToolTip("Blend the two poses around the image time when they are "
                                    f"at most {MAX_GAP_PERIODS:g} median pose periods apart, else "
                                    "take the nearest pose within the tolerance (--interpolate)")
        # Seven rows: the dock shares its tab area with the file list at 1366x768, and its last
        # row (interpolation) must be on screen without scrolling.
        form = QFormLayout(self)
        form.addRow("Position (m)", _row(self.values["x"], self.values["y"], self.values["z"]))
        form.addRow("Pose stamp", _row(self.values["stamp"], self.values["dt"]))
        form.addRow("File", self.values["source"])
        form.addRow("Matched", self.values["summary"])
        form.addRow("Tolerance", self.tolerance)
        form.addRow("Clock offset", self.offset)
        form.addRow(self.interpolate)
        for key in ("x", "y", "z", "stamp", "dt"):
            self.values[key].setToolTip({"x": "x (m)", "y": "y (m)", "z": "z (m)",
                                         "stamp": "pose stamp (ns)",
                                         "dt": "time gap to the image"}[key])
        self.tolerance.valueChanged.connect(self._settings_changed)
        self.offset.valueChanged.connect(self._settings_changed)
        self.interpolate.toggled.connect(self._settings_changed)

    # The window and older callers read these; the session holds them.
    @property
    def track(self) -> PoseTrack | None:
        return self.session.track

    @property
    def result(self) -> SyncResult | None:
        return self.session.result

    def load(self, path: str, names: list[str], topic: str | None = None,
             frame: str | None = None, reference: str | None = None) -> PoseTrack:
        """A pose file or ROS bag (``topic``/``frame`` pick within a bag, ``reference`` the
        frame a tf frame's position is given in). Raises
        AnnotationFileError for files that cannot be used, ChoiceNeeded when a bag holds
        several pose topics or tf child frames and none was named."""
        with _BagProgress(self.window(), path) as progress:
            track = load_pose_source(path, topic=topic, frame=frame, relative_to=reference,
                                     progress=progress)
        self.session.names = list(names)
        self.session.set_images(names)  # the stamps of the images, then one sync with the track
        self.session.set_track(track)
        self.load_error = None
        self._show_summary()
        return track

    def load_failed(self, path: str, reason: str) -> None:
        """``path`` was asked for and could not be loaded: nothing is matched, and the dock
        says why."""
        if self.session.track is None:
            self.load_error = reason
            self.values["source"].setText(f"no poses loaded: {reason}")
            self.values["source"].setToolTip(path)

    def load_asking(self, path: str, names: list[str],
                    picked: dict[str, str] | None = None) -> PoseTrack | None:
        """``load`` with the ``picked`` topic/frame, asking the user to pick one when the bag
        has several and none was given; None when they cancel. ``self.picked`` then says what
        was used, so the folder can remember it."""
        picked = dict(picked or {})
        while True:
            try:
                track = self.load(path, names, picked.get("topic"), picked.get("frame"),
                                  picked.get("reference"))
                self.picked = picked
                return track
            except ReadCancelled:
                return None
            except ChoiceNeeded as exc:
                if exc.option in picked:
                    raise
                choice = ask_bag_pick(self.window(), path, exc)
                if choice is None:
                    return None
                picked.update(choice)

    def unload(self) -> None:
        """Forget the pose file (it belongs to another folder): nothing is matched any more."""
        self.session.set_track(None)
        self.load_error = None
        for label in self.values.values():
            label.setText("–")
            label.setToolTip("")
        self.values["source"].setText(NO_POSES)
        self.synced.emit()

    def use_offset(self, offset_ms: float) -> float:
        """Interpolate at ``offset_ms`` (calibration's estimate), which re-syncs every image;
        returns the offset as the dock holds it (rounded to its step)."""
        self.interpolate.setChecked(True)
        self.offset.setValue(offset_ms)
        return self.offset.value()

    def set_images(self, names: list[str]) -> None:
        self.session.set_images(names)
        self._show_summary()

    def _settings_changed(self) -> None:
        self.session.tolerance_ms = self.tolerance.value()
        self.session.offset_ms = self.offset.value()
        self.session.interpolate = self.interpolate.isChecked()
        self.resync()

    def resync(self) -> None:
        self.session.resync()
        self._show_summary()

    def _show_summary(self) -> None:
        track = self.session.track
        if track is None or self.session.result is None:
            return
        self.values["source"].setText(os.path.basename(track.source))
        self.values["source"].setToolTip(f"{track.source}\nlayout {track.layout}, stamps from "
                                         f"{track.stamp_source}\n{track.report.summary()}")
        self.values["summary"].setText(f"{self.session.matched_count()} / "
                                       f"{len(self.session.names)} images")
        self.synced.emit()

    def unmatched_names(self) -> set[str]:
        return self.session.unmatched_names()

    def position_for(self, name: str) -> RobotPosition | None:
        return self.session.position_for(name)

    def overlay_line(self, name: str | None) -> str | None:
        """The canvas corner's robot line for image ``name`` (shown in the dock too): its pose,
        "no pose within tolerance" (a track missed it), or "no poses loaded" and why."""
        pose = self.show_image(name)
        if pose is not None:
            return (f"robot  x {pose.x:.3f}  y {pose.y:.3f}  z {pose.z:.3f}  "
                    f"(Δt {pose.dt_ms:+.1f} ms)")
        if self.track is not None:
            return "robot  no pose within tolerance"
        if self.load_error:
            return f"robot  no poses loaded: {self.load_error}"
        return None

    def show_image(self, name: str | None) -> RobotPosition | None:
        pos = self.position_for(name) if name else None
        if pos is None:
            for key in ("x", "y", "z", "stamp", "dt"):
                self.values[key].setText("–")
            if self.track is not None and name:
                self.values["dt"].setText("no pose within tolerance (unmatched)")
            return None
        self.values["x"].setText(f"{pos.x:.4f}")
        self.values["y"].setText(f"{pos.y:.4f}")
        self.values["z"].setText(f"{pos.z:.4f}")
        self.values["stamp"].setText(str(pos.stamp_ns))
        self.values["dt"].setText(f"{pos.dt_ms:+.1f} ms")
        return pos


def _row(*widgets: QWidget) -> QWidget:
    """Several values on one form row."""
    row = QWidget()
    layout = QHBoxLayout(row)
    layout.setContentsMargins(0, 0, 0, 0)
    for widget in widgets:
        layout.addWidget(widget)
    layout.addStretch(1)
    return row


class _BagProgress:
    """A cancellable progress dialog while a ROS bag is read (text pose files are quick): it
    appears only when the read takes longer than half a second."""

    def __init__(self, parent: QWidget | None, path: str) -> None:
        self.parent = parent
        self.dialog: QProgressDialog | None = None
        self.bag = is_bag(path)

    def __enter__(self) -> _BagProgress | None:
        if not self.bag:
            return None
        self.dialog = dialog = QProgressDialog("Reading robot poses from the bag…", "Cancel", 0,
                                               0, self.parent)
        dialog.setWindowModality(Qt.WindowModality.WindowModal)
        dialog.setMinimumDuration(500)
        return self

    def __call__(self, done: int, total: int) -> bool:
        assert self.dialog is not None  # handed to the reader by __enter__ only for a bag
        self.dialog.setMaximum(max(total, 1))
        self.dialog.setValue(min(done, max(total, 1)))
        QApplication.processEvents()
        return not self.dialog.wasCanceled()

    def __exit__(self, *exc: object) -> None:
        if self.dialog is not None:
            self.dialog.reset()
            self.dialog.deleteLater()
