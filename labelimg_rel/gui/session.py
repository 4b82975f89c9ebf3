"""The session: which save dir and pose file belong to the open image folder, always on show.

Opening a folder once kept the previous folder's save dir and poses, so the new images were shown
with the old folder's annotations of the same name and saved there with the old poses. Here every
image folder has its own record (gui/settings.py): opening a folder takes its last save dir (else
beside the images) and its last pose file (if it still exists) and drops a pose file that belongs
to another folder. A permanent status-bar label names all three (and the save format, when it
is the reference tool's JSON rather than VOC).

The save format is per folder too (LabelImg's format toggle, remembered): a team that hands its
files to the reference tool saves that folder as ``<stem>.json``; every other folder stays VOC.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from PyQt5.QtCore import QSize, Qt
from PyQt5.QtGui import QResizeEvent
from PyQt5.QtWidgets import QAction, QLabel, QSizePolicy

from ..dataset import FOLDER_FORMATS, Dataset, FileStamp
from ..errors import AnnotationFileError
from .document import AnnotationDocument
from .panels.files_panel import FileListModel
from .panels.pose_panel import PosePanel
from .reporting import Reporter
from .settings import Preferences

PART_WIDTH = 150  # px per path in the status bar: three fit beside the zoom at 1366x768
FORMAT_NAMES = {"voc": "VOC + relations (.xml)", "reference": "reference JSON (.json)",
                "yolo": "YOLO, boxes only (.txt + classes.txt)"}
FORMAT_WORDS = {"reference": "   Format: JSON", "yolo": "   Format: YOLO"}  # VOC needs no word


class SessionLabel(QLabel):
    """Image dir, save dir, pose file and camera file, their ends shown (elided on the left to
    the room the label is given), and the save format when it is not VOC; the full paths are
    in the tooltip. The status bar narrows it while a message needs the room (window_layout):
    paths are elided, messages never."""

    def __init__(self) -> None:
        super().__init__()
        self._parts: list[tuple[str, str]] = []
        self._suffix = ""
        self.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Preferred)
        self.setMinimumWidth(1)  # it may shrink to nothing: its text follows its width

    def show_session(self, image_dir: str | None, save_dir: str | None,
                     poses: str | None, save_format: str = "voc",
                     camera: str | None = None) -> None:
        if image_dir is None:
            self._parts, self._suffix = [], ""
            self.setText("No folder open")
            self.setToolTip("")
            return
        same = save_dir is None or os.path.abspath(save_dir) == os.path.abspath(image_dir)
        parts = [("Images", os.path.abspath(image_dir)),
                 ("Save", "beside the images" if same or save_dir is None
                  else os.path.abspath(save_dir)),
                 ("Poses", os.path.abspath(poses) if poses else "none")]
        if camera:
            parts.append(("Camera", os.path.abspath(camera)))
        self._parts = parts
        self._suffix = FORMAT_WORDS.get(save_format, "")
        self._elide()
        self.setToolTip("\n".join(f"{title}: {value}" for title, value in parts)
                        + f"\nSave format: {FORMAT_NAMES.get(save_format, save_format)}")

    def _text(self, part_width: int, words: bool = False) -> str:
        """With ``words``, what is no path ('beside the images', 'none') is kept whole."""
        metrics = self.fontMetrics()
        shown = []
        for title, value in self._parts:
            if title == "Camera":  # the file's name says which camera: keep it whole
                value = os.path.basename(value)
            elided = value if words and not os.path.isabs(value) else \
                metrics.elidedText(value, Qt.TextElideMode.ElideLeft, part_width)
            shown.append(f"{title}: {elided}")
        return "   ".join(shown) + self._suffix

    def full_width(self) -> int:
        """The width it takes with each path at its usual PART_WIDTH."""
        return self.fontMetrics().horizontalAdvance(self._text(PART_WIDTH)) + 8 \
            if self._parts else super().sizeHint().width()

    def sizeHint(self) -> QSize:  # noqa: N802
        hint = super().sizeHint()
        return QSize(self.full_width(), hint.height()) if self._parts else hint

    def _elide(self) -> None:
        """Each path gets an equal share of the width the label has (PART_WIDTH at most)."""
        if not self._parts:
            return
        room = self.width() if self.isVisible() and self.width() > 0 else self.full_width()
        # Words are kept whole while the paths still get room ('beside the images' read
        # '... the images'); squeezed further, they are elided as the paths are.
        metrics, paths = self.fontMetrics(), sum(os.path.isabs(v) for _, v in self._parts)
        whole = (room - metrics.horizontalAdvance(self._text(0, True)) - 8) // max(1, paths)
        if whole >= 48:
            text = self._text(min(PART_WIDTH, whole), True)
        else:
            fixed = metrics.horizontalAdvance(self._text(0)) + 8
            part = min(PART_WIDTH, (room - fixed) // len(self._parts))
            text = self._text(part) if part >= 24 else ""  # squeezed by a message: make way
        if text != self.text():
            self.setText(text)

    def resizeEvent(self, event: QResizeEvent | None) -> None:  # noqa: N802
        super().resizeEvent(event)
        self._elide()


class Session:
    """The window's folder (its Dataset), save dir and pose file, kept consistent and
    remembered per folder. ``save_open_image()`` saves the open image's edits before the save
    format changes (False: the user stayed); ``reload_image()`` shows the open image as on
    disk; ``poses_tried(loaded)`` follows every attempt to load a pose file."""

    def __init__(self, prefs: Preferences, doc: AnnotationDocument, files: FileListModel,
                 poses: PosePanel, status: Reporter,
                 save_open_image: Callable[[], bool], reload_image: Callable[[], None],
                 poses_tried: Callable[[bool], None]) -> None:
        self.prefs = prefs
        self.doc = doc
        self.files = files
        self.poses = poses
        self.status = status
        self.save_open_image = save_open_image
        self.reload_image = reload_image
        self.poses_tried = poses_tried
        self.dataset: Dataset | None = None  # the open image folder
        self.label = SessionLabel()
        self.poses_path: str | None = None  # the loaded pose file
        self.poses_owner: str | None = None  # the image folder it was loaded for
        self.pose_pick: dict[str, str] = {}  # its bag topic/frame, if it is a bag
        self.camera_path: str | None = None  # the camera file in use (named in the label)
        # File → Save in Reference JSON Format / in YOLO Format, by the format each turns on.
        self.format_toggles: dict[str, QAction] = {}
        self.label.show_session(None, None, None)

    def attach_format_toggle(self, toggle: QAction, save_format: str = "reference") -> None:
        """A menu toggle that shows whether the open folder saves in ``save_format`` (its
        trigger calls :meth:`set_save_format`)."""
        self.format_toggles[save_format] = toggle
        self.show()

    def set_camera(self, path: str | None) -> None:
        self.camera_path = path
        self.show()

    def save_dir_for(self, image_dir: str, explicit: str | None) -> tuple[str | None, str]:
        """The save dir to open ``image_dir`` with (None = beside the images) and a note."""
        if explicit:
            return explicit, ""
        remembered = self.prefs.folder(image_dir).save_dir
        if not remembered or os.path.isdir(remembered):
            return remembered or None, ""
        return None, f"The remembered save dir {remembered} is gone: saving beside the images"

    def save_format_for(self, image_dir: str) -> str:
        """The format this folder was last saved in ("voc" when never chosen)."""
        remembered = self.prefs.folder(image_dir).save_format
        return remembered if remembered in FOLDER_FORMATS else "voc"

    def dataset_for(self, image_dir: str, save_dir: str | None) -> Dataset:
        """The window's Dataset for ``image_dir``, saving in that folder's own format.
        Raises AnnotationFileError like Dataset (not a folder, cannot list)."""
        return Dataset(image_dir, save_dir, save_format=self.save_format_for(image_dir))

    def set_save_format(self, save_format: str) -> bool:
        """Switch the open folder's save format (the File menu toggle) and remember it.

        Unsaved edits of the open image are saved in the NEW format first: saving them in the
        old one would leave an XML beside the JSON that hides it (and blocks every later
        reference save of that image). Then the image is reloaded, so the file shown is the one
        the next save writes. False (old format kept) when there is no folder or the user
        cancels the save."""
        old = self.dataset
        if old is None or save_format == old.save_format:
            if old is None and save_format != "voc":
                self.status.message("Open a folder first: the save format is chosen per "
                                    "image folder", 5000)
            self.show()
            return old is not None
        new = Dataset(old.image_dir, old.save_dir, save_format=save_format)
        name = self.doc.name or None
        if name is not None:
            try:  # the open image's new target as it is now: a later change is a conflict
                new.stamps[name] = FileStamp.of(new.save_path(name))
            except AnnotationFileError:
                pass  # not a regular file: the save reports it
        self.dataset = new
        if self.doc.is_dirty() and not self.doc.read_only and not self.save_open_image():
            self.dataset = old
            self.show()
            return False
        self.prefs.remember_folder(new.image_dir, save_format=save_format)
        self.files.set_dataset(new)  # statuses follow the new file precedence
        self.files.set_unmatched(self.poses.unmatched_names())
        if name is not None:
            self.reload_image()
        self.show()
        self.status.message(f"Saving this folder as {FORMAT_NAMES[save_format]}", 6000)
        return True

    def opened(self, dataset: Dataset, poses: str | None = None,
               pick: dict[str, str] | None = None) -> str:
        """``dataset`` is now the open folder: remember it; swap the pose file for this
        folder's (``poses`` with its bag ``pick``, else its record's). Returns a note for the
        status bar ("" if none)."""
        self.dataset = dataset
        image_dir = os.path.abspath(dataset.image_dir)
        self.prefs.set_text("last_dir", image_dir)
        self.prefs.remember_folder(image_dir, save_dir=os.path.abspath(dataset.save_dir))
        note = ""
        if self.poses_owner is not None and self.poses_owner != image_dir:
            self.drop_poses()
        if poses is None and self.poses_path is None:
            record = self.prefs.folder(image_dir)
            remembered = record.poses
            if remembered and os.path.exists(remembered):  # a ROS 2 bag is a folder
                poses = remembered
                pick = {k: v for k, v in (("topic", record.pose_topic),
                                          ("frame", record.pose_frame),
                                          ("reference", record.pose_reference)) if v}
            elif remembered:
                note = f"The remembered pose file {remembered} is gone: no poses loaded"
        if poses is not None:
            self.load_poses(poses, pick)
        elif self.poses_path is not None and self.poses_owner is None:
            self.poses_loaded(self.poses_path, self.pose_pick)  # loaded before a folder: adopted
        self.show()
        return note

    def first_image(self, dataset: Dataset) -> str | None:
        """The image to show on opening ``dataset``: the one open when the folder was last
        left (relaunch goes on where the user was), else the first."""
        last = self.prefs.folder(dataset.image_dir).last_image
        if last and last in dataset.images:  # once per folder opened
            return last
        return dataset.images[0] if dataset.images else None

    def remember_image(self) -> None:
        """Note the open image for its folder (on leaving the folder and on close)."""
        dataset, name = self.dataset, self.doc.name
        if dataset is not None and name:
            self.prefs.remember_folder(dataset.image_dir, last_image=name)

    def load_poses(self, path: str, pick: dict[str, str] | None = None) -> bool:
        """A pose file or bag (``pick``: its "topic"/"frame", asked for when needed)."""
        dataset = self.dataset
        try:
            track = self.poses.load_asking(path, dataset.images if dataset else [], pick)
        except AnnotationFileError as exc:
            self.poses.load_failed(path, exc.reason)
            self.status.error("Cannot load robot poses", str(exc))
            self.poses_tried(False)
            return False
        if track is None:
            return False
        self.poses_loaded(path, self.poses.picked)
        # It said 'Loaded 251 poses (rostopic-pose)', a code, not whether they fit the images
        # (the file is named beside it; the layout is in the dock's tooltip). Kept short: the
        # paths beside it make room for it.
        total = len(dataset.images) if dataset else 0
        self.status.message(f"Loaded {len(track)} poses: {self.poses.session.matched_count()}"
                            f" of {total} images matched", 8000)
        self.poses_tried(True)
        return True

    def poses_loaded(self, path: str, pick: dict[str, str] | None = None) -> None:
        self.poses_path = os.path.abspath(path)
        self.pose_pick = dict(pick or {})
        dataset = self.dataset
        self.poses_owner = os.path.abspath(dataset.image_dir) if dataset else None
        if dataset is not None:
            self.prefs.remember_folder(dataset.image_dir, poses=self.poses_path,
                                       pose_topic=self.pose_pick.get("topic", ""),
                                       pose_frame=self.pose_pick.get("frame", ""),
                                       pose_reference=self.pose_pick.get("reference", ""))
        self.show()

    def drop_poses(self) -> None:
        """Unload the pose track (it belongs to another folder)."""
        self.poses.unload()
        self.poses_path = self.poses_owner = None
        self.files.set_unmatched(set())

    def inputs(self) -> list[str]:
        """What an export must never write into: image dir, save dir, pose file."""
        dataset = self.dataset
        paths = [dataset.image_dir, dataset.save_dir] if dataset is not None else []
        return paths + ([self.poses_path] if self.poses_path else [])

    def export_dir(self) -> str:
        dataset = self.dataset
        assert dataset is not None
        return (self.prefs.folder(dataset.image_dir).export_dir
                or os.path.join(os.path.dirname(os.path.abspath(dataset.image_dir)), "vg_export"))

    def show(self) -> None:
        """Refresh the status-bar label and the format toggle from the open dataset."""
        dataset = self.dataset  # an open folder without images is still open (len 0)
        save_format = dataset.save_format if dataset is not None else "voc"
        self.label.show_session(dataset.image_dir if dataset is not None else None,
                                dataset.save_dir if dataset is not None else None,
                                self.poses_path,
                                save_format, self.camera_path)
        for fmt, toggle in self.format_toggles.items():
            toggle.blockSignals(True)
            toggle.setChecked(save_format == fmt)
            toggle.setEnabled(dataset is not None)
            toggle.blockSignals(False)
