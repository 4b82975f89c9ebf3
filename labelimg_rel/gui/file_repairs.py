"""Repairs of the open image's file that the window offers as one undo step each.

* Relations another tool stripped: LabelImg's save (and other VOC tools) rewrites our file
  without ``<relation>``, ``<id>`` and ``<robot_position>``. When the file's history holds a
  version with relations on boxes that are still there, the status bar and the Issues dock say
  so, and Fix puts them back onto the matching boxes (label + IoU, reported per box).
* Repeated identical relations (a script, a merge): the image opens with each relation once
  instead of refusing the whole file; Fix makes that the edit, so the next save writes each once.
* A reference JSON that holds only other images' entries: said (no fix; the image has no labels).
* A file with shapes that are not boxes (labelme polygons, points...): the status bar and the
  Issues dock say how many were not read (no fix; the file keeps them, a save writes the boxes).

Nothing here writes a file: the fix changes the document, the user saves it as any edit.
"""

from __future__ import annotations

import os

from PyQt5.QtCore import QObject, Qt
from PyQt5.QtWidgets import QMessageBox, QWidget

from ..errors import AnnotationFileError
from ..model import ImageAnnotation
from ..relations_lost import RelationsLost, find_relations_lost, restore_relations
from ..review import Issue
from .document import AnnotationDocument
from .panels.issues_panel import IssuesPanel
from .reporting import Reporter
from .restore_commands import ForgetRepeats, ReplaceAnnotation
from .services import OpenFolder

LOST, REPEATED, NO_ENTRY = "relations_lost", "duplicate relation", "no_entry"
NOT_READ = "not read"


class FileRepairs(QObject):
    """Reads the open image for the window (:meth:`load`), lists the file's faults in the
    Issues dock's file section and fixes them when its Fix is pressed."""

    def __init__(self, parent: QWidget, doc: AnnotationDocument, folder: OpenFolder,
                 issues: IssuesPanel, status: Reporter) -> None:
        super().__init__(parent)
        self.parent_widget = parent  # what the report box is shown over
        self.doc = doc
        self.folder = folder
        self.issues = issues
        self.status = status
        self.lost: RelationsLost | None = None
        self.repeats: list[str] = []  # the open file's repeated relations (kept once); live
        self._loaded: tuple[str, list[str]] | None = None  # what load() found, for reset
        self.last_report: list[str] = []  # per box, after the last restore (also shown)
        self.report_box: QMessageBox | None = None
        doc.reset.connect(self._opened)
        doc.edited.connect(self._show)
        issues.fix_requested.connect(self._fix_requested)

    # ---- reading ----------------------------------------------------------------------------
    def load(self, name: str) -> tuple[ImageAnnotation | None, str | None]:
        """The dataset's reading of ``name``; a VOC file whose only fault is a repeated
        identical relation opens with each relation once (noted) instead of read-only."""
        ds = self.folder.dataset
        assert ds is not None
        repeats: list[str] = []
        self._loaded = (name, repeats)  # also when the file turns out unreadable
        try:
            ann, source = ds.load(name)
        except AnnotationFileError as strict:
            problems: list[tuple[str, str]] = []
            try:
                ann, source = ds.load(name, problems)
            except AnnotationFileError:
                raise strict from None
            if not problems or any(kind != "duplicate" for kind, _ in problems):
                raise strict from None
            repeats += [message for _kind, message in problems]
        return ann, source

    def _opened(self) -> None:
        """After a load (or a whole-model undo step): what the file lost, what it repeats."""
        doc, ds = self.doc, self.folder.dataset
        if self._loaded is not None:  # the image was just read
            name, repeats = self._loaded
            self._loaded = None
            self.repeats[:] = repeats if name == doc.name else []
            if self.repeats:
                n = len(self.repeats)
                self.status.message(
                    f"{os.path.basename(doc.source_path or '')} repeats {n} identical "
                    f"relation{'s' if n != 1 else ''}: shown once (Issues dock: Fix)", 10000)
            not_read = ds.not_read.get(name) if ds is not None and name == doc.name else None
            if not_read and not self.repeats:
                self.status.message(
                    f"{os.path.basename(doc.source_path or '')}: " + "; ".join(not_read), 15000)
        elif not doc.name:
            self.repeats.clear()
        # else: a whole-model undo step on the same image; its notes stay
        self.lost = None
        ann, path = doc.ann, doc.source_path
        if ann is not None and path and ds is not None and not ann.relations \
                and not doc.read_only:
            self.lost = find_relations_lost(ann, path, image_dirs=[ds.image_dir],
                                            image_name=doc.name)
            if self.lost is not None:
                self.status.message(self.lost_message(), 15000)
        self._show()

    def lost_message(self) -> str:
        """The status bar's line about stripped relations ("" when none were)."""
        return self.lost_short() if self.lost is not None else ""

    def _lost_text(self) -> str:
        lost = self.lost
        assert lost is not None
        n = len(lost.restorable)
        name = os.path.basename(self.doc.source_path or "")
        more = f" ({lost.unplaceable} more name boxes no longer there)" if lost.unplaceable \
            else ""
        return (f"{name} was saved by another tool without relations: {n} relation"
                f"{'s' if n != 1 else ''} can be restored{more} from version "
                f"#{lost.version.index} ({lost.version.writer})")

    def lost_short(self) -> str:
        """The same, short enough for the status bar beside the session paths."""
        assert self.lost is not None
        n = len(self.lost.restorable)
        return (f"{os.path.basename(self.doc.source_path or '')} was saved by another tool "
                f"without relations: {n} relation{'s' if n != 1 else ''} can be restored "
                "(Issues dock: Fix)")

    def _show(self) -> None:
        issues = []
        ds, doc = self.folder.dataset, self.doc
        note = ds.notes.get(doc.name) if ds is not None and doc.name else None
        if note and doc.source_path:  # a reference JSON holding only other images' entries
            issues.append(Issue(NO_ENTRY, f"{os.path.basename(doc.source_path)} {note}: "
                                          "this image opens unlabelled"))
        for skipped in ds.not_read.get(doc.name, []) if ds is not None and doc.name else []:
            issues.append(Issue(NOT_READ, f"{os.path.basename(doc.source_path or '')}: "
                                          f"{skipped} (the file keeps them)"))
        if self.lost is not None:
            issues.append(Issue(LOST, self._lost_text() + ". Fix restores them."))
        if self.repeats:
            n = len(self.repeats)
            issues.append(Issue(REPEATED, f"the file repeats {n} identical relation"
                                f"{'s' if n != 1 else ''}, shown once: "
                                + "; ".join(self.repeats[:3])
                                + (" …" if n > 3 else "") + ". Fix writes each once."))
        texts = {LOST: "Fix: restore the lost relations", REPEATED: "Fix: keep each relation once"}
        fixable = [i for i in issues if i.kind in texts]
        self.issues.set_file_issues(
            issues, "" if not fixable else texts[fixable[0].kind] if len(fixable) == 1
            else "Fix the selected issue")

    # ---- fixing -----------------------------------------------------------------------------
    def _fix_requested(self, kind: str) -> None:
        self.fix(kind)

    def fix(self, kind: str) -> bool:
        doc = self.doc
        if doc.ann is None or doc.read_only:
            self.status.message("This image is read-only", 4000)
            return False
        if kind not in (LOST, REPEATED):  # an issue without a fix was selected: the first fix
            kind = LOST if self.lost is not None else REPEATED
        if kind == LOST and self.lost is not None:
            return self.restore_lost()
        if kind == REPEATED and self.repeats:
            n = len(self.repeats)
            doc.push(ForgetRepeats(doc, self.repeats, self.repeats))
            self.status.message(f"{n} repeated relation(s) kept once: Ctrl+S writes "
                                           "the file so (Ctrl+Z undoes)", 8000)
            return True
        return False

    def restore_lost(self) -> bool:
        doc, lost = self.doc, self.lost
        assert doc.ann is not None and lost is not None
        restored = restore_relations(doc.ann, lost)
        n = len(lost.restorable)
        doc.push(ReplaceAnnotation(doc, restored, f"Restore {n} relations lost to another tool"))
        matched = sum(m.previous_id is not None for m in lost.matches)
        self.last_report = [m.describe() for m in lost.matches]
        summary = (f"Restored {n} relation(s) onto {matched} of {len(lost.matches)} boxes "
                   f"from version #{lost.version.index}: Ctrl+S writes them, Ctrl+Z undoes")
        self.status.message(summary, 15000)
        self._report(summary)
        return True

    def _report(self, summary: str) -> None:
        """The per-box matching, in a box that does not take the keys from the canvas."""
        if self.report_box is not None:
            self.report_box.close()
        box = self.report_box = QMessageBox(
            QMessageBox.Icon.Information, "Relations restored", summary,
            QMessageBox.StandardButton.Ok, self.parent_widget)
        box.setInformativeText("\n".join(f"• {line}" for line in self.last_report))
        box.setAttribute(Qt.WidgetAttribute.WA_DeleteOnClose)
        box.setAttribute(Qt.WidgetAttribute.WA_ShowWithoutActivating)
        box.setWindowModality(Qt.WindowModality.NonModal)
        box.finished.connect(lambda _r: setattr(self, "report_box", None))
        box.show()
