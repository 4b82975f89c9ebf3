"""File → Export Visual Genome…: options, then the export under a cancellable progress dialog.

The output folder is checked before the dialog closes: a folder that is or holds an input, or
holds files that are not a previous export, is refused with the reason (an export into a folder
holding someone's results.txt once deleted it); replacing a previous export is asked first.
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Callable
from dataclasses import replace

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import (
    QAction,
    QApplication,
    QCheckBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFileDialog,
    QFormLayout,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QMenu,
    QMessageBox,
    QProgressDialog,
    QPushButton,
    QWidget,
)

from ..camera import Camera
from ..dataset import Dataset
from ..errors import AnnotationFileError
from ..export import (
    DEFAULT_TEST_FRACTION,
    ExportCancelled,
    ExportOptions,
    ExportSummary,
    check_output_dir,
    export_vg,
    pose_options,
)
from ..export_coco import CocoPoses, coco_target_is_input, coco_target_ok, export_coco
from ..model import LabelSet
from ..pose_session import PoseSession
from .reporting import Reporter
from .session import Session


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def confirm_output_dir(parent: QWidget | None, out_dir: str, inputs: list[str]) -> bool:
    """May the export write ``out_dir``? Refusals are shown with their reason, replacing a
    previous export is asked; False means: pick another folder."""
    try:
        kind = check_output_dir(out_dir, inputs)
    except AnnotationFileError as exc:
        QMessageBox.warning(parent, "Cannot export there",
                            f"The output folder {exc.reason.split(';')[0]}.\n\n"
                            f"{os.path.abspath(out_dir)}\n\n"
                            "Nothing was written. Pick a new or empty folder, or a previous "
                            "export to replace.")
        return False
    if kind != "previous":
        return True
    answer = QMessageBox.question(
        parent, "Replace previous export",
        f"Replace the previous export in {os.path.abspath(out_dir)}?\n\n"
        "It is replaced whole once the new export is complete.",
        QMessageBox.StandardButtons(QMessageBox.StandardButton.Yes)
        | QMessageBox.StandardButton.No, QMessageBox.StandardButton.No)
    return answer == QMessageBox.StandardButton.Yes


PATH_FIELD_MAX_PX = 760  # the widest output field that still fits a 1366 px screen


class ExportDialog(QDialog):
    def __init__(self, parent: QWidget | None, out_dir: str,
                 inputs: list[str] | None = None) -> None:
        super().__init__(parent)
        self.inputs = list(inputs or [])
        self.setWindowTitle("Export Visual Genome")
        self.out = QLineEdit(out_dir)
        # The field was ~140 px wide and showed '/det2home/vg_export' of a longer path: wide
        # enough for the whole path (up to what fits a 1366 px screen).
        self.out.setMinimumWidth(min(max(360, self.out.fontMetrics().horizontalAdvance(
            out_dir) + 24), PATH_FIELD_MAX_PX))
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        row = QHBoxLayout()
        row.addWidget(self.out, 1)
        row.addWidget(browse)
        self.only_verified = QCheckBox("Only verified images")
        self.include_unlabelled = QCheckBox("Include unlabelled images")
        self.sgg = QCheckBox("Also write Scene-Graph-Benchmark h5 (needs h5py)")
        self.sgg.setEnabled(importlib.util.find_spec("h5py") is not None)
        self.test_fraction = QDoubleSpinBox()
        self.test_fraction.setRange(0.0, 1.0)
        self.test_fraction.setSingleStep(0.05)
        self.test_fraction.setValue(DEFAULT_TEST_FRACTION)  # as the command line
        # Each option says what it does (as its command-line twin's --help), and the split
        # is offered only with the h5 it splits: it was live with nothing to apply to.
        self.only_verified.setToolTip("Export only images marked verified (Space)")
        self.include_unlabelled.setToolTip("Also export images without an annotation file, "
                                           "with no objects")
        self.sgg.setToolTip("Also write VG-SGG-with-attri.h5 and VG-SGG-dicts-with-attri.json"
                            " for Scene-Graph-Benchmark" if self.sgg.isEnabled() else
                            "Needs the h5py package: pip install 'labelimg-rel[sgg]'")
        self.test_fraction.setToolTip("Share of the images in the h5 test split; the rest is "
                                      f"train (default {DEFAULT_TEST_FRACTION:.2f})")
        self.out.setToolTip("A new or empty folder, or a previous export (replaced whole)")
        fraction_label = QLabel("Test fraction (h5 split)")
        for widget in (fraction_label, self.test_fraction):
            widget.setEnabled(False)
            self.sgg.toggled.connect(widget.setEnabled)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButtons(QDialogButtonBox.StandardButton.Ok)
            | QDialogButtonBox.StandardButton.Cancel, parent=self)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form = QFormLayout(self)
        form.addRow("Output folder", row)
        form.addRow(self.only_verified)
        form.addRow(self.include_unlabelled)
        form.addRow(self.sgg)
        form.addRow(fraction_label, self.test_fraction)
        form.addRow(buttons)

    def out_dir(self) -> str:
        return self.out.text().strip()

    def accept(self) -> None:
        """Close only for a folder the export may write (else say why and stay open)."""
        if not self.out_dir():
            QMessageBox.warning(self, "No output folder", "The export needs an output folder.")
            return
        if confirm_output_dir(self, self.out_dir(), self.inputs):
            super().accept()

    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export to", self.out.text())
        if folder:
            self.out.setText(folder)

    def options(self, poses: PoseSession | None, camera: Camera | None = None
                ) -> ExportOptions:
        """The export options, with the pose dock's track and sync settings as they are, and
        the window's camera (robot_pixel)."""
        chosen = ExportOptions(only_verified=self.only_verified.isChecked(),
                               include_unlabelled=self.include_unlabelled.isChecked(),
                               sgg=self.sgg.isChecked(),
                               test_fraction=self.test_fraction.value(), camera=camera)
        return replace(chosen, **pose_options(poses))


def run_export(parent: QWidget, dataset: Dataset, out_dir: str, labels: LabelSet,
               opts: ExportOptions) -> ExportSummary | None:
    """Export with a progress dialog; None when cancelled. Raises AnnotationFileError/OSError."""
    progress = QProgressDialog("Exporting Visual Genome…", "Cancel", 0, len(dataset.images),
                               parent)
    progress.setWindowModality(Qt.WindowModality.WindowModal)
    progress.setMinimumDuration(300)

    def step(done: int, total: int) -> bool:
        progress.setMaximum(total)
        progress.setValue(done)
        QApplication.processEvents()
        return not progress.wasCanceled()

    try:
        return export_vg(dataset, out_dir, labels, opts, step)
    except ExportCancelled:
        return None
    except OSError as exc:
        raise AnnotationFileError(out_dir, f"export failed: {exc}") from exc
    finally:
        progress.reset()
        progress.deleteLater()


class ExportFlow:
    """File → Export for the session's folder. ``leave_image()`` saves (or asks about) the open
    image's edits first, False to stay; ``poses()`` and ``camera()`` give the pose dock's
    session and the window's camera as they are at export time."""

    def __init__(self, parent: QWidget, session: Session, labels: LabelSet,
                 status: Reporter, leave_image: Callable[[], bool],
                 poses: Callable[[], PoseSession | None],
                 camera: Callable[[], Camera | None]) -> None:
        self.parent = parent
        self.session = session
        self.labels = labels
        self.status = status
        self.leave_image = leave_image
        self.poses = poses
        self.camera = camera
        self.last_export: ExportSummary | None = None  # tests, scripts

    def ask_and_export(self) -> None:
        """The dialog (it checks the folder or refuses), then the export."""
        if self.session.dataset is None or not self.leave_image():
            return
        dlg = ExportDialog(self.parent, self.session.export_dir(), self.session.inputs())
        if dlg.exec_() == QDialog.DialogCode.Accepted:
            self.export_to(dlg.out_dir(), dlg.options(self.poses(), self.camera()))

    def export_to(self, out_dir: str, opts: ExportOptions) -> None:
        """Export the open folder to ``out_dir``, saying in the window what happened."""
        dataset = self.session.dataset
        assert dataset is not None
        try:
            summary = run_export(self.parent, dataset, out_dir, self.labels, opts)
        except AnnotationFileError as exc:
            self.status.error("Export failed", f"{exc}\n\nNo partial export was left behind.")
            return
        if summary is None:
            self.status.message("Export cancelled; nothing was written", 6000)
            return
        self.session.prefs.remember_folder(dataset.image_dir,
                                           export_dir=os.path.abspath(out_dir))
        text = (f"Exported {_count(summary.images, 'image')}, "  # it said '1 images'
                f"{_count(summary.boxes, 'object')}, "
                f"{_count(summary.relations, 'relationship')} to {summary.out_dir}")
        if summary.skipped:
            self.status.error("Export finished with skipped images",
                              text + f"\n\nSkipped {len(summary.skipped)}:\n"
                              + "\n".join(summary.skipped[:20]))
        else:
            self.status.message(text, 8000)
        self.last_export = summary

    def add_coco_action(self, menu: QMenu, after: QAction) -> QAction:
        """File → Export COCO JSON…, placed after ``after`` (the VG export)."""
        act = QAction("Export COCO &JSON…", self.parent)
        act.setToolTip("One COCO instances file of this folder, relationships included (as "
                       "labelimg-rel export coco)")
        act.triggered.connect(lambda _checked=False: self.ask_and_export_coco())
        entries = menu.actions()
        at = entries.index(after) + 1
        menu.insertAction(entries[at] if at < len(entries) else None, act)
        return act

    def ask_and_export_coco(self) -> None:
        """File → Export COCO JSON…: the window had no COCO export (only ``export coco``)."""
        if self.session.dataset is None or not self.leave_image():
            return
        start = os.path.join(os.path.dirname(self.session.export_dir()), "coco.json")
        path, _ = QFileDialog.getSaveFileName(self.parent, "Export COCO JSON", start,
                                              "COCO JSON (*.json)")
        if path:
            self.export_coco_to(path)

    def export_coco_to(self, path: str) -> bool:
        """One COCO file of the folder (relationships included), the dock's pose sync applied
        as the VG export does; a path that is a folder or an input is refused with why."""
        dataset = self.session.dataset
        assert dataset is not None
        why = coco_target_ok(path) or coco_target_is_input(path, dataset, None)
        if why:
            self.status.error("Cannot export there", f"{path} {why}. Nothing was written.")
            return False
        session = self.poses()
        poses = None if session is None or session.track is None else CocoPoses(
            session.track, session.tolerance_ms, session.offset_ms, session.interpolate,
            session.max_gap_ms)
        summary = export_coco(dataset, path, self.labels, poses=poses)
        text = (f"Exported {_count(summary.images, 'image')}, "
                f"{_count(summary.boxes, 'object')}, "
                f"{_count(summary.relations, 'relationship')} to {path} (COCO)")
        if summary.skipped:
            self.status.error("COCO export finished with skipped images",
                              text + f"\n\nSkipped {len(summary.skipped)}:\n"
                              + "\n".join(summary.skipped[:20]))
        else:
            self.status.message(text, 8000)
        return True
