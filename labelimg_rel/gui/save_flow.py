"""Saving the open image so that no file is lost, misplaced or silently overwritten.

Two things can stop a save. Someone else changed the file since it was opened (ConflictError):
the user chooses whose version wins, or writes theirs elsewhere. Or the file cannot be written
(read-only, a folder in the way, disk full): on Ctrl+S the error is shown and the edits stay open;
when leaving the image (next image, another folder, closing) the user may Retry, Save As…,
Discard or Cancel, so the window can always be closed. A write we refuse (RefusedError: in the
reference format, an XML beside the JSON that would hide it) takes the same way, with its reason.

In the reference format, what the JSON cannot hold of the image (two related boxes with one
label, flags, the robot position) is said once per image after its first save, never dropped
silently.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox, QWidget

from ..autosave import Autosave
from ..dataset import Dataset, file_info, write_reference_copy
from ..errors import AnnotationFileError, ConflictError, RefusedError
from ..formats.voc import write_voc
from ..model import ImageAnnotation, LabelSet, RobotPosition
from .document import AnnotationDocument
from .panels.files_panel import FileListModel
from .reporting import Reporter
from .save_dialogs import (
    CANCEL,
    DISCARD,
    KEEP_MINE,
    LOAD_THEIRS,
    SAVE_AS,
    ask_conflict,
    ask_save_failed,
    ask_save_path,
)
from .services import OpenFolder


class SaveFlow:
    """Ctrl+S and the save before leaving an image. ``robot_position(name)``: the pose the
    loaded pose file gives that image; ``reload_image()``: show the open image as on disk."""

    def __init__(self, parent: QWidget, doc: AnnotationDocument, folder: OpenFolder,
                 files: FileListModel, labels: LabelSet, status: Reporter,
                 autosave: Autosave, robot_position: Callable[[str], RobotPosition | None],
                 reload_image: Callable[[], None]) -> None:
        self.parent = parent
        self.doc = doc
        self.folder = folder
        self.files = files
        self.labels = labels
        self.status = status
        self.autosave = autosave
        self.robot_position = robot_position
        self.reload_image = reload_image
        self.last_warnings: list[str] = []  # the losses shown after the last save (tests)
        self.loss_box: QMessageBox | None = None
        # A folder saved as YOLO: what its .txt could not hold is explained there (yolo_format).
        self.explain_yolo: Callable[[str, list[str]], None] | None = None

    def _open(self) -> tuple[Dataset, ImageAnnotation, str] | None:
        """The folder, the annotation and the name being saved; None with nothing open."""
        ds, ann, name = self.folder.dataset, self.doc.ann, self.doc.name
        return (ds, ann, name) if ds is not None and ann is not None and name else None

    def save(self, leaving: bool = False) -> bool:
        """Save the open image. True when the caller may go on: the edits are in the dataset,
        in a file the user picked, or knowingly dropped."""
        opened = self._open()
        if opened is None:
            return False
        ds, ann, name = opened
        doc, status = self.doc, self.status
        if doc.read_only:
            status.error("Not saved", f"{doc.source_path}: {doc.read_only_reason}"
                         "\n\nThe file is left untouched.")
            return False
        pose = self.robot_position(name)
        if pose is not None:  # derived from the loaded pose file, so not an undo step
            ann.robot_position = pose
        force = False
        while True:
            try:
                path = ds.save(name, ann, force=force)
            except ConflictError as exc:
                choice = ask_conflict(self.parent, name, exc.path)
                if choice == KEEP_MINE:
                    force = True
                elif choice == LOAD_THEIRS:
                    self.reload_image()
                    status.message(f"Loaded their {exc.path}; your edits were dropped", 8000)
                    return True
                elif choice == SAVE_AS:
                    if self.save_copy():
                        return self._left_behind(leaving)
                else:
                    return False
                continue
            except AnnotationFileError as exc:
                if not leaving:
                    title = "Save refused" if isinstance(exc, RefusedError) else "Save failed"
                    status.error(title, f"{exc}\n\nYour edits are still open.")
                    return False
                choice = ask_save_failed(self.parent, name, str(exc))
                if choice == DISCARD:
                    status.message(f"Edits to {name} discarded", 8000)
                    return self._left_behind(leaving)
                if choice == CANCEL:
                    return False
                if choice == SAVE_AS and self.save_copy():
                    return self._left_behind(leaving)
                continue  # Retry, or Save As… cancelled: ask again
            self._saved(ds, ann, name, path)
            return True

    def _left_behind(self, leaving: bool) -> bool:
        """The edits went elsewhere or were dropped: when leaving, the document is done with
        (replaced or closed), so nothing is left to ask about (a second close must not ask)."""
        if leaving:
            self.doc.mark_saved()
        return True

    def _saved(self, ds: Dataset, ann: ImageAnnotation, name: str, path: str) -> None:
        self.doc.source_path = path
        self.doc.mark_saved(ds.stamps.get(name))
        self.files.set_info(name, file_info(ann, path, self.labels))
        self.status.message(f"Saved {path}", 3000)
        losses = ds.new_warnings(name, ann)
        if losses:
            self._show_losses(name, path, losses)

    def _show_losses(self, name: str, path: str, losses: list[str]) -> None:
        """Say once what the reference JSON lost: in the status bar, and in a non-modal box
        when a relation end can no longer be told apart (the saved graph means less)."""
        self.last_warnings = losses
        self.status.message(f"Saved; not kept in {os.path.basename(path)}: "
                            + "; ".join(losses), 15000)
        ds = self.folder.dataset
        if self.explain_yolo is not None and ds is not None and ds.save_format == "yolo":
            self.explain_yolo(path, losses)  # kept in the history; explained once per folder
            return
        if not any("boxes are labelled" in loss for loss in losses):
            return
        if self.loss_box is not None:
            self.loss_box.close()
        box = self.loss_box = QMessageBox(
            QMessageBox.Icon.Information, "Saved with losses",
            f"{name} was saved in the reference format, which cannot hold all of it:",
            QMessageBox.StandardButton.Ok, self.parent)
        box.setInformativeText("\n".join(f"• {loss}" for loss in losses)
                               + "\n\nSave this folder as VOC (File menu) to keep everything.")
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        # The next D press stays on the canvas.
        box.setAttribute(Qt.WidgetAttribute.WA_ShowWithoutActivating)
        box.setWindowModality(Qt.WindowModality.NonModal)
        box.finished.connect(lambda _r: setattr(self, "loss_box", None))
        box.show()

    def save_copy(self) -> bool:
        """Write the user's version to a file they pick; the dataset's file is not touched.
        False when they cancel or the write fails (the question is asked again)."""
        opened = self._open()
        if opened is None:
            return False
        ds, ann, name = opened
        target = os.path.abspath(ds.save_path(name))
        stem = os.path.splitext(os.path.basename(target))[0]
        reference = ds.save_format == "reference"
        path = ask_save_path(self.parent,
                             os.path.join(os.path.dirname(target),
                                          f"{stem}.mine.{'json' if reference else 'xml'}"),
                             reference)
        if not path:
            return False
        try:
            if os.path.abspath(path) == target or (
                    os.path.exists(path) and os.path.samefile(path, target)):
                raise AnnotationFileError(path, "is the file being protected; pick another one")
            if path.lower().endswith(".json"):  # the format the name asks for
                write_reference_copy(path, ann)
            else:
                write_voc(ann, path)
        except (AnnotationFileError, OSError) as exc:
            QMessageBox.warning(self.parent, "Not saved", f"Your version was not written: {exc}")
            return False
        self.status.message(f"Your version of {name} is in {path}; {target} was not touched",
                            10000)
        return True

    def before_leaving(self, ask: bool = False) -> bool:
        """Before leaving the image: autosave, or ask when autosave is off (or ``ask``).
        False = stay."""
        doc, name = self.doc, self.doc.name
        if not doc.is_dirty() or doc.read_only or not name:
            return True
        if self.autosave.on and not ask:
            return self.save(leaving=True)
        buttons = QMessageBox.StandardButton
        answer = QMessageBox.question(
            self.parent, "Unsaved changes", f"{name} has unsaved changes. Save them?",
            QMessageBox.StandardButtons(buttons.Save) | buttons.Discard | buttons.Cancel,
            buttons.Save)
        if answer == buttons.Save:
            return self.save(leaving=True)
        return answer == buttons.Discard
