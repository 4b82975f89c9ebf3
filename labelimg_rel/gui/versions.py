"""The open image's kept versions (the folder's history, ``labelimg_rel/history.py``) in a dock
beside the undo history, and restoring one as an undo step on the document, never as a silent
file write: the user sees it, can undo it, and saves it like any edit (a conflict still asks).
"""

from __future__ import annotations

import hashlib
import os

from PyQt5.QtCore import QObject
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import QAction, QDockWidget, QWidget

from ..errors import AnnotationFileError
from ..history import Version, parse_version, versions
from .document import AnnotationDocument
from .panels.versions_panel import VersionsPanel
from .reporting import Reporter
from .restore_commands import ReplaceAnnotation
from .services import OpenFolder
from .window_layout import scrolled

SHORTCUT = "Ctrl+H"


class FileVersions(QObject):
    """Offers ``dock`` (for the window to tab beside the undo history) and ``action``
    (Ctrl+H, for the Edit menu; the window adds it so its shortcut works)."""

    def __init__(self, parent: QWidget, doc: AnnotationDocument, folder: OpenFolder,
                 status: Reporter) -> None:
        super().__init__(parent)
        self.doc = doc
        self.folder = folder
        self.status = status
        self.panel = VersionsPanel()
        self.dock = QDockWidget("Versions", parent)
        self.dock.setObjectName("versions_dock")
        self.dock.setWidget(scrolled(self.panel))  # it may share a short section of the column
        self.action = QAction("File V&ersions…", parent)
        self.action.setShortcut(QKeySequence(SHORTCUT))
        self.action.setToolTip("Every kept version of this image's file; restore one as an "
                               "undo step")
        self.action.triggered.connect(self.show)
        self.panel.restore_requested.connect(self._restore_requested)
        self.dock.visibilityChanged.connect(self._visibility_changed)
        doc.reset.connect(self.refresh)
        doc.undo_group.cleanChanged.connect(lambda _clean: self.refresh())  # a save kept one

    def _restore_requested(self, path: str, index: int) -> None:
        self.restore(path, index)

    def _visibility_changed(self, shown: bool) -> None:
        if shown:
            self.refresh()

    def paths(self) -> list[str]:
        """The files whose versions are listed: the one the image was read from, and the
        save target (they differ when a reference JSON is saved as VOC, say)."""
        doc, ds = self.doc, self.folder.dataset
        if ds is None or not doc.name:
            return []
        return list(dict.fromkeys(p for p in (doc.source_path, ds.save_path(doc.name)) if p))

    def found(self) -> list[tuple[str, Version]]:
        pairs = [(path, v) for path in self.paths() for v in versions(path)]
        return sorted(pairs, key=lambda pv: (pv[1].time, pv[1].index), reverse=True)

    def refresh(self) -> None:
        if not self.dock.isVisible():
            return  # read when shown: no listing on every image switch for a hidden dock
        paths = self.paths()
        if not paths:
            self.panel.clear()
            return
        found = self.found()
        self.panel.show_versions(", ".join(os.path.basename(p) for p in paths), found)
        newest = {path: v for path, v in reversed(found)}  # each file's newest kept version
        if any(not self._on_disk_is(path, v) for path, v in newest.items()):
            self.panel.note.setText(self.panel.note.text() + ". The file on disk now is none "
                                    "of them (another program wrote it); it is kept before a "
                                    "writer of ours replaces it")

    @staticmethod
    def _on_disk_is(path: str, version: Version) -> bool:
        try:
            with open(path, "rb") as fh:
                return hashlib.sha256(fh.read()).hexdigest()[:len(version.sha)] == version.sha
        except OSError:
            return True  # no file: nothing unkept to speak of

    def show(self) -> None:
        self.dock.show()
        self.dock.raise_()
        self.refresh()

    def restore(self, path: str, index: int) -> bool:
        """Version ``index`` of ``path`` into the document, as one undo step."""
        doc, ds = self.doc, self.folder.dataset
        if doc.ann is None or ds is None:
            return False
        if doc.read_only:
            self.status.message("This image is read-only", 4000)
            return False
        try:
            ann = parse_version(path, index, [ds.image_dir], doc.name)
        except AnnotationFileError as exc:
            self.status.error("Cannot restore that version", str(exc))
            return False
        writer = next((v.writer for v in versions(path) if v.index == index), "?")
        doc.push(ReplaceAnnotation(doc, ann, f"Restore version #{index} ({writer})"))
        self.status.message(
            f"Version #{index} of {os.path.basename(path)} restored: {len(ann.boxes)} boxes, "
            f"{len(ann.relations)} relations (Ctrl+Z undoes it, Ctrl+S writes it)", 10000)
        return True

