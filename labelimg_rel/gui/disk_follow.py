"""The window follows the disk: label files written by others show up while the folder is open.

Another annotator's window, ``labelimg-rel propagate`` or ``suggest --write``, a training script
or LabelImg may write the folder's label files at any time. The file list (status, counts, issue
counts, hence N) is re-read for every file that appeared, changed or vanished, and images copied
into the folder join the list in its order. The open image:
with no unsaved edits it is reloaded (the status bar says so); with edits, they are kept and the
next save asks whose version wins (the dataset's stamp still names what was loaded).
"""

from __future__ import annotations

import os
from collections.abc import Callable

from PyQt5.QtCore import QObject, Qt, QTimer
from PyQt5.QtWidgets import QApplication

from ..dataset import Dataset, FileStamp
from ..errors import AnnotationFileError
from ..model import LabelSet
from .document import AnnotationDocument
from .folder_watch import FolderWatch
from .panels.files_panel import FileListModel
from .reporting import Reporter
from .services import OpenFolder

ROWS_PER_TICK = 40  # file-list rows re-read per event-loop turn: a folder-wide rewrite
RETRY_MS = 200  # the open image waits while a dialog or menu is open or a button is held


def _stamp(path: str | None) -> FileStamp | None:
    try:
        return FileStamp.of(path) if path else None
    except AnnotationFileError:
        return None  # not a regular file: the load or the save says so


def _same(a: FileStamp | None, b: FileStamp | None) -> bool:
    return a is b or (a is not None and a.same_content(b))


class DiskFollow(QObject):
    """``reload_image()`` shows the open image as on disk; ``busy()`` is true while a gesture
    that a reload would break is in progress (drawing a box); ``lost_note()`` is what the
    reloaded file lost to another tool ("" if nothing)."""

    def __init__(self, parent: QObject, doc: AnnotationDocument, folder: OpenFolder,
                 files: FileListModel, labels: LabelSet, status: Reporter,
                 reload_image: Callable[[], None], busy: Callable[[], bool],
                 lost_note: Callable[[], str]) -> None:
        super().__init__(parent)
        self.doc = doc
        self.folder = folder
        self.files = files
        self.labels = labels
        self.status = status
        self.reload_image = reload_image
        self.busy = busy
        self.lost_note = lost_note
        self.watch = FolderWatch(self)
        self.watch.changed.connect(self.files_changed)
        self.watch.images_changed.connect(self.images_changed)
        self._by_stem: dict[str, list[str]] = {}
        self._queue: list[str] = []  # file-list rows to re-read, in order, each once
        self._queued: set[str] = set()
        self._drain = QTimer(self)
        self._drain.setInterval(0)
        self._drain.timeout.connect(self._drain_some)
        self._retry = QTimer(self)
        self._retry.setSingleShot(True)
        self._retry.timeout.connect(self.check_current)
        self._source: str | None = None
        self._source_stamp: FileStamp | None = None
        self.reloads = 0  # the open image was reloaded from disk this many times
        # called after images joined the list (the pose sync takes them in)
        self.images_added: list[Callable[[], None]] = []
        files.modelReset.connect(self._dataset_changed)
        doc.reset.connect(self._image_opened)
        doc.views_reset.connect(self._watch_image)  # the watch can wait for the frame

    @property
    def dataset(self) -> Dataset | None:
        return self.folder.dataset

    @property
    def current(self) -> str | None:
        return self.doc.name or None

    def _dataset_changed(self) -> None:
        ds = self.files.dataset
        self._queue.clear()
        self._queued.clear()
        if ds is None:
            self.watch.stop()
            self._by_stem = {}
            return
        by_stem: dict[str, list[str]] = {}
        for name in ds.images:
            by_stem.setdefault(os.path.splitext(name)[0], []).append(name)
        self._by_stem = by_stem
        self.watch.watch([ds.image_dir, ds.save_dir])

    def _image_opened(self) -> None:
        """Remember the file the open image was read from (its names are watched after the
        new image's first frame: _watch_image)."""
        doc = self.doc
        self._source = doc.source_path
        self._source_stamp = _stamp(doc.source_path)

    def _watch_image(self) -> None:
        doc, ds = self.doc, self.dataset
        if ds is not None and doc.name:
            self.watch.watch_files([ds.save_path(doc.name)]
                                   + ([doc.source_path] if doc.source_path else []))

    # ---- reacting ---------------------------------------------------------------------------
    def files_changed(self, stems: set[str]) -> None:
        ds = self.dataset
        if ds is None:
            return
        ds.refresh()  # the cached listing predates these files
        current = self.current
        for stem in stems:
            for name in self._by_stem.get(stem, ()):
                if name == current:
                    self.check_current()
                self._enqueue(name)  # the open image's row too, unless edited
        if self._queue and not self._drain.isActive():
            self._drain.start()

    def images_changed(self, added: set[str], removed: set[str]) -> None:
        """Images copied into the folder join the Files list where its order puts them (the
        current image and the selection stay); deleted ones are said, with how to list the
        folder anew (their rows stay: the open one may be among them)."""
        parts = []
        ds = self.dataset
        new = ds.add_images(added) if ds is not None and added else []
        if ds is not None and new:
            self.files.add_names(new, [ds.info(n, self.labels) for n in new])
            for name in new:
                self._by_stem.setdefault(os.path.splitext(name)[0], []).append(name)
            self.watch.images = self.watch.images | set(new)  # known from now on
            for follow in self.images_added:
                follow()
            parts.append(f"{len(new)} image{'s' if len(new) != 1 else ''} added to the list")
        if removed:
            current = self.current
            gone = "" if current not in removed else f", {current} among them"
            parts.append(f"{len(removed)} removed{gone} (Ctrl+U lists the folder anew)")
        if parts:
            self.status.message(f"Image folder changed: {' and '.join(parts)}", 15000)

    def _enqueue(self, name: str) -> None:
        if name not in self._queued:
            self._queued.add(name)
            self._queue.append(name)

    def _drain_some(self) -> None:
        ds, model = self.dataset, self.files
        chunk, self._queue = self._queue[:ROWS_PER_TICK], self._queue[ROWS_PER_TICK:]
        self._queued.difference_update(chunk)
        if ds is not None:
            for name in chunk:
                if name != self.current or not self.doc.is_dirty():
                    model.set_info(name, ds.info(name, self.labels))
        if not self._queue:
            self._drain.stop()

    def changed_since_opened(self) -> bool:
        """The open image's files are not what the window read or last saved."""
        ds, doc, name = self.dataset, self.doc, self.current
        if ds is None or name is None:
            return False
        try:
            if ds.changed_on_disk(name):
                return True
        except AnnotationFileError:
            return True
        if ds.annotation_path(name) != doc.source_path:
            return True  # a file appeared that now wins, or the one read is gone
        if doc.source_path in (None, ds.save_path(name)) or doc.source_path != self._source:
            return False  # read from (or saved to) the save target: its stamp above covers it
        return not _same(self._source_stamp, _stamp(doc.source_path))

    def check_current(self) -> None:
        """Reload the open image if it changed on disk and has no unsaved edits; with edits,
        keep them and say that the save will ask."""
        doc, ds, name = self.doc, self.dataset, self.current
        if name is None or ds is None:
            return
        if QApplication.activeModalWidget() is not None or self.busy() or \
                QApplication.activePopupWidget() is not None or \
                QApplication.mouseButtons() != Qt.MouseButton.NoButton:
            self._retry.start(RETRY_MS)  # not in the middle of a question or a drag
            return
        if not self.changed_since_opened():
            return
        shown = os.path.basename(doc.source_path or ds.save_path(name))
        if doc.is_dirty():
            self.status.message(f"{shown} changed on disk: your edits are kept, the save "
                                "will ask whose version wins", 10000)
            self._source_stamp = _stamp(doc.source_path)  # said once per change
            return
        self.reloads += 1
        self.reload_image()
        shown = os.path.basename(doc.source_path or shown)
        lost = self.lost_note()  # what the other tool dropped, if it did
        self.status.message(lost or f"{shown} changed on disk (another program or "
                                    "annotator): reloaded", 15000)
        current = self.current
        if current is not None:
            self._enqueue(current)  # its file-list row follows the file too
            self._drain.start()
