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
from typing import TYPE_CHECKING

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox

from ..dataset import file_info, write_reference_copy
from ..errors import AnnotationFileError, ConflictError, RefusedError
from ..formats.voc import write_voc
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

if TYPE_CHECKING:
    from .main_window import MainWindow


class SaveFlow:
    def __init__(self, window: MainWindow) -> None:
        self.w = window
        self.last_warnings: list[str] = []  # the losses shown after the last save (tests)
        self.loss_box: QMessageBox | None = None

    def save(self, leaving: bool = False) -> bool:
        """Save the open image. True when the caller may go on: the edits are in the dataset,
        in a file the user picked, or knowingly dropped."""
        w = self.w
        if w.dataset is None or w.doc.ann is None or w.current is None:
            return False
        if w.doc.read_only:
            w.report_error("Not saved", f"{w.doc.source_path}: {w.doc.read_only_reason}"
                           "\n\nThe file is left untouched.")
            return False
        pose = w.pose_panel.position_for(w.current)
        if pose is not None:  # derived from the loaded pose file, so not an undo step
            w.doc.ann.robot_position = pose
        force = False
        while True:
            try:
                path = w.dataset.save(w.current, w.doc.ann, force=force)
            except ConflictError as exc:
                choice = ask_conflict(w, w.current, exc.path)
                if choice == KEEP_MINE:
                    force = True
                elif choice == LOAD_THEIRS:
                    w.reload_current()
                    w.statusBar().showMessage(f"Loaded their {exc.path}; your edits were "
                                              "dropped", 8000)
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
                    w.report_error(title, f"{exc}\n\nYour edits are still open.")
                    return False
                choice = ask_save_failed(w, w.current, str(exc))
                if choice == DISCARD:
                    w.statusBar().showMessage(f"Edits to {w.current} discarded", 8000)
                    return self._left_behind(leaving)
                if choice == CANCEL:
                    return False
                if choice == SAVE_AS and self.save_copy():
                    return self._left_behind(leaving)
                continue  # Retry, or Save As… cancelled: ask again
            self._saved(path)
            return True

    def _left_behind(self, leaving: bool) -> bool:
        """The edits went elsewhere or were dropped: when leaving, the document is done with
        (replaced or closed), so nothing is left to ask about (a second close must not ask)."""
        if leaving:
            self.w.doc.mark_saved()
        return True

    def _saved(self, path: str) -> None:
        w = self.w
        w.doc.source_path = path
        w.doc.mark_saved(w.dataset.stamps.get(w.current))
        w.files_panel.model.set_info(w.current, file_info(w.doc.ann, path, w.labels))
        w.statusBar().showMessage(f"Saved {path}", 3000)
        losses = w.dataset.new_warnings(w.current, w.doc.ann)
        if losses:
            self._show_losses(path, losses)

    def _show_losses(self, path: str, losses: list[str]) -> None:
        """Say once what the reference JSON lost: in the status bar, and in a non-modal box
        when a relation end can no longer be told apart (the saved graph means less)."""
        w = self.w
        self.last_warnings = losses
        w.statusBar().showMessage(f"Saved; not kept in {os.path.basename(path)}: "
                                  + "; ".join(losses), 15000)
        if w.dataset.save_format == "yolo":  # kept in the history; explained once per folder
            w.yolo_format.explain(path, losses)
            return
        if not any("boxes are labelled" in loss for loss in losses):
            return
        if self.loss_box is not None:
            self.loss_box.close()
        box = self.loss_box = QMessageBox(
            QMessageBox.Information, "Saved with losses",
            f"{w.current} was saved in the reference format, which cannot hold all of it:",
            QMessageBox.Ok, w)
        box.setInformativeText("\n".join(f"• {loss}" for loss in losses)
                               + "\n\nSave this folder as VOC (File menu) to keep everything.")
        box.setAttribute(Qt.WA_DeleteOnClose)
        box.setAttribute(Qt.WA_ShowWithoutActivating)  # the next D press stays on the canvas
        box.setWindowModality(Qt.NonModal)
        box.finished.connect(lambda _r: setattr(self, "loss_box", None))
        box.show()

    def save_copy(self) -> bool:
        """Write the user's version to a file they pick; the dataset's file is not touched.
        False when they cancel or the write fails (the question is asked again)."""
        w = self.w
        target = os.path.abspath(w.dataset.save_path(w.current))
        stem = os.path.splitext(os.path.basename(target))[0]
        reference = w.dataset.save_format == "reference"
        path = ask_save_path(w, os.path.join(os.path.dirname(target),
                                             f"{stem}.mine.{'json' if reference else 'xml'}"),
                             reference)
        if not path:
            return False
        try:
            if os.path.abspath(path) == target or (
                    os.path.exists(path) and os.path.samefile(path, target)):
                raise AnnotationFileError(path, "is the file being protected; pick another one")
            if path.lower().endswith(".json"):  # the format the name asks for
                write_reference_copy(path, w.doc.ann)
            else:
                write_voc(w.doc.ann, path)
        except (AnnotationFileError, OSError) as exc:
            QMessageBox.warning(w, "Not saved", f"Your version was not written: {exc}")
            return False
        w.statusBar().showMessage(f"Your version of {w.current} is in {path}; "
                                  f"{target} was not touched", 10000)
        return True

    def before_leaving(self, ask: bool = False) -> bool:
        """Before leaving the image: autosave, or ask when autosave is off. False = stay."""
        w = self.w
        if not w.doc.is_dirty() or w.doc.read_only or w.current is None:
            return True
        if w.acts.autosave.isChecked() and not ask:
            return self.save(leaving=True)
        answer = QMessageBox.question(
            w, "Unsaved changes", f"{w.current} has unsaved changes. Save them?",
            QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel, QMessageBox.Save)
        if answer == QMessageBox.Save:
            return self.save(leaving=True)
        return answer == QMessageBox.Discard
