"""The session: which save dir and pose file belong to the open image folder, always on show.

Opening a folder once kept the previous folder's save dir and poses, so the new images were shown
with the old folder's annotations of the same name and saved there with the old poses. Here every
image folder has its own record (gui/settings.py): opening a folder takes its last save dir (else
beside the images) and its last pose file (if it still exists) and drops a pose file that belongs
to another folder. A permanent status-bar label names all three.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QLabel

from ..dataset import Dataset

if TYPE_CHECKING:
    from .main_window import MainWindow

PART_WIDTH = 150  # px per path in the status bar: three fit beside the zoom at 1366x768


class SessionLabel(QLabel):
    """Image dir, save dir and pose file, their ends shown (elided on the left); the full
    paths are in the tooltip."""

    def show_session(self, image_dir: str | None, save_dir: str | None,
                     poses: str | None) -> None:
        if image_dir is None:
            self.setText("No folder open")
            self.setToolTip("")
            return
        same = save_dir is None or os.path.abspath(save_dir) == os.path.abspath(image_dir)
        parts = [("Images", os.path.abspath(image_dir)),
                 ("Save", "beside the images" if same else os.path.abspath(save_dir)),
                 ("Poses", os.path.abspath(poses) if poses else "none")]
        metrics = self.fontMetrics()
        self.setText("   ".join(f"{title}: {metrics.elidedText(value, Qt.ElideLeft, PART_WIDTH)}"
                                for title, value in parts))
        self.setToolTip("\n".join(f"{title}: {value}" for title, value in parts))


class Session:
    """The window's folder, save dir and pose file, kept consistent and remembered per folder."""

    def __init__(self, window: MainWindow) -> None:
        self.w = window
        self.label = SessionLabel()
        self.poses_path: str | None = None  # the loaded pose file
        self.poses_owner: str | None = None  # the image folder it was loaded for
        self.label.show_session(None, None, None)

    def save_dir_for(self, image_dir: str, explicit: str | None) -> tuple[str | None, str]:
        """The save dir to open ``image_dir`` with (None = beside the images) and a note."""
        if explicit:
            return explicit, ""
        remembered = self.w.prefs.folder(image_dir).save_dir
        if not remembered or os.path.isdir(remembered):
            return remembered or None, ""
        return None, f"The remembered save dir {remembered} is gone: saving beside the images"

    def opened(self, dataset: Dataset, poses: str | None = None) -> str:
        """Remember the folder; swap the pose file for this folder's (``poses``, else its
        record's). Returns a note for the status bar ("" if none)."""
        w, image_dir = self.w, os.path.abspath(dataset.image_dir)
        w.prefs.set_text("last_dir", image_dir)
        w.prefs.remember_folder(image_dir, save_dir=os.path.abspath(dataset.save_dir))
        note = ""
        if self.poses_owner is not None and self.poses_owner != image_dir:
            self.drop_poses()
        if poses is None and self.poses_path is None:
            remembered = w.prefs.folder(image_dir).poses
            if remembered and os.path.isfile(remembered):
                poses = remembered
            elif remembered:
                note = f"The remembered pose file {remembered} is gone: no poses loaded"
        if poses is not None:
            w.load_poses(poses)
        elif self.poses_path is not None and self.poses_owner is None:
            self.poses_loaded(self.poses_path)  # loaded before any folder was open: adopted
        self.show()
        return note

    def poses_loaded(self, path: str) -> None:
        self.poses_path = os.path.abspath(path)
        dataset = self.w.dataset
        self.poses_owner = os.path.abspath(dataset.image_dir) if dataset else None
        if dataset is not None:
            self.w.prefs.remember_folder(dataset.image_dir, poses=self.poses_path)
        self.show()

    def drop_poses(self) -> None:
        """Unload the pose track (it belongs to another folder)."""
        self.w.pose_panel.unload()
        self.poses_path = self.poses_owner = None
        self.w.files_panel.model.set_unmatched(set())

    def inputs(self) -> list[str]:
        """What an export must never write into: image dir, save dir, pose file."""
        dataset = self.w.dataset
        paths = [dataset.image_dir, dataset.save_dir] if dataset is not None else []
        return paths + ([self.poses_path] if self.poses_path else [])

    def export_dir(self) -> str:
        dataset = self.w.dataset
        assert dataset is not None
        return (self.w.prefs.folder(dataset.image_dir).export_dir
                or os.path.join(os.path.dirname(os.path.abspath(dataset.image_dir)), "vg_export"))

    def show(self) -> None:
        dataset = self.w.dataset
        self.label.show_session(dataset.image_dir if dataset else None,
                                dataset.save_dir if dataset else None, self.poses_path)
