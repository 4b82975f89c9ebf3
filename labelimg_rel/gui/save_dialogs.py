"""The questions a save can raise: whose version wins a conflict, what to do when a write fails.

Each returns a plain choice string, so the flow in save_flow.py reads as a decision table. The
buttons carry object names (the choice strings), so tests press them as a user would.
"""

from __future__ import annotations

import os

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QFileDialog, QMessageBox, QWidget

KEEP_MINE, LOAD_THEIRS, SAVE_AS, CANCEL = "keep_mine", "load_theirs", "save_as", "cancel"
RETRY, DISCARD = "retry", "discard"


def _ask(parent: QWidget | None, title: str, text: str, info: str,
         buttons: list[tuple[str, str, QMessageBox.ButtonRole]]) -> str:
    """A modal warning with the given (choice, label, role) buttons; Esc and closing = Cancel."""
    box = QMessageBox(QMessageBox.Warning, title, text, QMessageBox.NoButton, parent)
    box.setTextFormat(Qt.TextFormat.PlainText)  # a reason's "<annotation>" shows as written
    box.setInformativeText(info)
    choices = {}
    for choice, label, role in buttons:
        button = box.addButton(label, role)
        assert button is not None  # a button made from a text and a role always is
        button.setObjectName(choice)
        choices[choice] = button
    box.setEscapeButton(choices[CANCEL])
    box.setDefaultButton(choices[CANCEL])  # Enter by habit must not overwrite or discard
    box.exec_()
    clicked = box.clickedButton()
    box.deleteLater()
    return next((c for c, b in choices.items() if b is clicked), CANCEL)


def ask_conflict(parent: QWidget | None, name: str, path: str) -> str:
    """KEEP_MINE, LOAD_THEIRS, SAVE_AS or CANCEL for a file someone else changed."""
    return _ask(
        parent, "File changed on disk",
        f"{os.path.basename(path)} was changed by someone else since you opened {name}; "
        f"saving now would overwrite their work.\n\n{path}",
        "Keep mine: replace their file with your version.\n"
        "Load theirs: DROP your edits to this image and show their file.\n"
        "Save mine as…: write your version to another file; theirs stays as it is.\n"
        "Cancel: write nothing and stay on this image with your edits.",
        [(KEEP_MINE, "Keep mine", QMessageBox.AcceptRole),
         (LOAD_THEIRS, "Load theirs", QMessageBox.DestructiveRole),
         (SAVE_AS, "Save mine as…", QMessageBox.ActionRole),
         (CANCEL, "Cancel", QMessageBox.RejectRole)])


def ask_save_failed(parent: QWidget | None, name: str, reason: str) -> str:
    """RETRY, SAVE_AS, DISCARD or CANCEL when the annotation of ``name`` cannot be written
    (``reason`` names the file: "path: why")."""
    return _ask(
        parent, "Save failed",
        f"Your edits to {name} could not be saved: {reason}",
        "Retry: try again (after freeing space or fixing the folder).\n"
        "Save As…: write your version to another file.\n"
        "Discard changes: drop your edits to this image and go on.\n"
        "Cancel: stay on this image with your edits.",
        [(RETRY, "Retry", QMessageBox.AcceptRole),
         (SAVE_AS, "Save As…", QMessageBox.ActionRole),
         (DISCARD, "Discard changes", QMessageBox.DestructiveRole),
         (CANCEL, "Cancel", QMessageBox.RejectRole)])


def ask_save_path(parent: QWidget | None, suggested: str, reference: bool = False) -> str:
    """A file to write the user's version to ("" when cancelled), in the folder's save format
    unless they pick the other. Qt's own dialog, so it behaves the same everywhere and tests
    can fill it in."""
    filters = ["VOC annotation (*.xml)", "Reference JSON (*.json)"]
    dlg = QFileDialog(parent, "Save my version as", suggested,
                      ";;".join(filters[::-1] if reference else filters))
    dlg.setAcceptMode(QFileDialog.AcceptSave)
    dlg.setDefaultSuffix("json" if reference else "xml")
    dlg.setOption(QFileDialog.DontUseNativeDialog, True)
    dlg.selectFile(suggested)
    accepted = dlg.exec_() == QFileDialog.Accepted
    files = dlg.selectedFiles()
    dlg.deleteLater()
    return files[0] if accepted and files else ""
