"""Undo steps that put back a whole earlier state of the open image: a kept version from the
file's history, the relations another tool stripped, each repeated relation once.

They change the document only (the file is written by the next save, as for any edit), so a
restore is never a silent file write and Ctrl+Z takes it back.
"""

from __future__ import annotations

from PyQt5.QtWidgets import QUndoCommand

from ..model import ImageAnnotation
from .document import AnnotationDocument


def as_this_image(new: ImageAnnotation, current: ImageAnnotation) -> ImageAnnotation:
    """``new``'s labels under the open image's own name, folder and path (a kept version or
    another tool's file may name them differently)."""
    out = new.copy()
    out.filename, out.folder, out.path = current.filename, current.folder, current.path
    return out


class ReplaceAnnotation(QUndoCommand):
    """The open image's whole annotation replaced by ``new`` (boxes, ids, relations, flags);
    undo puts the previous model object back, so earlier steps on the stack still apply."""

    def __init__(self, doc: AnnotationDocument, new: ImageAnnotation, text: str) -> None:
        super().__init__(text)
        self.doc = doc
        assert doc.ann is not None
        self.new = as_this_image(new, doc.ann)
        self.old: ImageAnnotation = doc.ann

    def _show(self, ann: ImageAnnotation) -> None:
        self.doc.ann = ann
        self.doc.reset.emit()  # every view rebuilds from the model, as after opening
        self.doc.verified_changed.emit(ann.verified)

    def redo(self) -> None:
        self.old = self.doc.ann or self.old
        self._show(self.new)

    def undo(self) -> None:
        self._show(self.old)


class ForgetRepeats(QUndoCommand):
    """The file repeats identical relations; the model holds each once already. This step
    makes that the edit (the next save writes each relation once) and clears the notes."""

    def __init__(self, doc: AnnotationDocument, notes: list[str], held: list[str]) -> None:
        n = len(notes)
        super().__init__(f"Keep {n} repeated relation{'s' if n != 1 else ''} once")
        self.doc, self.notes, self.held = doc, list(notes), held  # ``held``: the live list

    def redo(self) -> None:
        self.held.clear()  # the document's ``edited`` (the stack moved) refreshes the issues

    def undo(self) -> None:
        self.held[:] = self.notes
