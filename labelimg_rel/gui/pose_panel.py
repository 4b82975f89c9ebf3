"""The pose dock: the robot end-effector position synced to the current image, and sync settings.

The pose track and its sync live here (a view of derived data, not annotation edits); the window
asks ``position_for`` when it saves, so the matched position is written with the annotation.
"""

from __future__ import annotations

import os

import numpy as np
from PyQt5.QtCore import pyqtSignal
from PyQt5.QtWidgets import QCheckBox, QDoubleSpinBox, QFormLayout, QLabel, QWidget

from ..formats.poses import PoseTrack, load_poses
from ..model import RobotPosition
from ..sync import DEFAULT_TOLERANCE_MS, SyncResult, sync_images


class PosePanel(QWidget):
    synced = pyqtSignal()  # the match of every image may have changed

    def __init__(self) -> None:
        super().__init__()
        self.track: PoseTrack | None = None
        self.result: SyncResult | None = None
        self.names: list[str] = []
        self._row: dict[str, int] = {}
        self.values = {k: QLabel("–") for k in ("x", "y", "z", "stamp", "dt", "source",
                                                   "summary")}
        self.values["source"].setWordWrap(True)
        self.values["summary"].setWordWrap(True)
        self.tolerance = QDoubleSpinBox()
        self.tolerance.setRange(0.1, 10_000)
        self.tolerance.setValue(DEFAULT_TOLERANCE_MS)
        self.tolerance.setSuffix(" ms")
        self.offset = QDoubleSpinBox()
        self.offset.setRange(-1e7, 1e7)
        self.offset.setSuffix(" ms")
        self.interpolate = QCheckBox("Interpolate between poses")
        form = QFormLayout(self)
        for label, key in (("x (m)", "x"), ("y (m)", "y"), ("z (m)", "z"),
                           ("Pose stamp (ns)", "stamp"), ("Time gap", "dt"), ("File", "source"),
                           ("Matched", "summary")):
            form.addRow(label, self.values[key])
        form.addRow("Tolerance", self.tolerance)
        form.addRow("Clock offset", self.offset)
        form.addRow(self.interpolate)
        self.tolerance.valueChanged.connect(self.resync)
        self.offset.valueChanged.connect(self.resync)
        self.interpolate.toggled.connect(self.resync)

    def load(self, path: str, names: list[str]) -> PoseTrack:
        """Raises AnnotationFileError for files that cannot be used."""
        self.track = load_poses(path)
        self.set_images(names)
        return self.track

    def unload(self) -> None:
        """Forget the pose file (it belongs to another folder): nothing is matched any more."""
        self.track = None
        self.result = None
        for label in self.values.values():
            label.setText("–")
            label.setToolTip("")
        self.synced.emit()

    def set_images(self, names: list[str]) -> None:
        self.names = list(names)
        self._row = {n: i for i, n in enumerate(self.names)}
        self.resync()

    def resync(self) -> None:
        if self.track is None or not self.names:
            self.result = None
            return
        self.result, _known = sync_images(self.names, self.track, None, self.tolerance.value(),
                                          self.offset.value(), self.interpolate.isChecked())
        matched = int(self.result.matched.sum())
        self.values["source"].setText(os.path.basename(self.track.source))
        self.values["source"].setToolTip(f"{self.track.source}\nlayout {self.track.layout}, "
                                         f"stamps from {self.track.stamp_source}\n"
                                         f"{self.track.report.summary()}")
        self.values["summary"].setText(f"{matched} / {len(self.names)} images")
        self.synced.emit()

    def unmatched_names(self) -> set[str]:
        if self.result is None:
            return set()
        return {self.names[i] for i in np.flatnonzero(~self.result.matched)}

    def position_for(self, name: str) -> RobotPosition | None:
        i = self._row.get(name)
        if self.result is None or i is None or self.track is None:
            return None
        return self.result.position(i, self.track.frame_id)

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
