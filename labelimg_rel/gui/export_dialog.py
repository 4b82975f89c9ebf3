"""File → Export Visual Genome…: options, then the export under a cancellable progress dialog."""

from __future__ import annotations

import importlib.util

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication, QCheckBox, QDialog, QDialogButtonBox, QDoubleSpinBox, \
    QFileDialog, QFormLayout, QHBoxLayout, QLineEdit, QProgressDialog, QPushButton, QWidget

from ..dataset import Dataset
from ..errors import AnnotationFileError
from ..export import ExportCancelled, ExportOptions, ExportSummary, export_vg
from ..formats.poses import PoseTrack
from ..model import LabelSet


class ExportDialog(QDialog):
    def __init__(self, parent: QWidget | None, out_dir: str) -> None:
        super().__init__(parent)
        self.setWindowTitle("Export Visual Genome")
        self.out = QLineEdit(out_dir)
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
        buttons = QDialogButtonBox(QDialogButtonBox.Ok | QDialogButtonBox.Cancel, parent=self)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form = QFormLayout(self)
        form.addRow("Output folder", row)
        form.addRow(self.only_verified)
        form.addRow(self.include_unlabelled)
        form.addRow(self.sgg)
        form.addRow("Test fraction (h5 split)", self.test_fraction)
        form.addRow(buttons)

    def _browse(self) -> None:
        folder = QFileDialog.getExistingDirectory(self, "Export to", self.out.text())
        if folder:
            self.out.setText(folder)

    def options(self, poses: PoseTrack | None) -> ExportOptions:
        return ExportOptions(only_verified=self.only_verified.isChecked(),
                             include_unlabelled=self.include_unlabelled.isChecked(),
                             sgg=self.sgg.isChecked(), test_fraction=self.test_fraction.value(),
                             poses=poses)


def run_export(parent: QWidget, dataset: Dataset, out_dir: str, labels: LabelSet,
               opts: ExportOptions) -> ExportSummary | None:
    """Export with a progress dialog; None when cancelled. Raises AnnotationFileError/OSError."""
    progress = QProgressDialog("Exporting Visual Genome…", "Cancel", 0, len(dataset.images),
                               parent)
    progress.setWindowModality(Qt.WindowModal)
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
