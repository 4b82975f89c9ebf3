"""Which annotation files of the open folder appeared, changed or vanished, as they do.

The window used to read the folder once: a label file another program wrote afterwards was
never seen, and the next save replaced it. Here the image and save dirs are watched with a
QFileSystemWatcher (a rename into the folder, as every atomic writer does, is seen at once), the
open image's own files are watched too (an in-place rewrite, as LabelImg does, changes no
directory entry), and a periodic re-stat of the folder's annotation files catches what a watch
cannot report (in-place rewrites of other files, network and FUSE mounts where inotify is
silent). Checks are debounced but never postponed indefinitely: a writer rewriting a file every
millisecond still gets one check per ``DEBOUNCE_MS``.

A check stats every annotation file of the folder (10,000 files: about 0.2 s on a loaded
laptop), so it runs in a thread, one at a time, and the re-stat's period grows to five times
what a check takes: the window never waits for it.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterable

from PyQt5.QtCore import QFileSystemWatcher, QObject, QTimer, pyqtSignal

from ..images import is_image_name

ANNOTATION_EXTS = (".xml", ".json")
DEBOUNCE_MS = 100
POLL_MS = 700  # the re-stat fallback: a change nobody reported is seen within a second

Snapshot = dict[str, tuple[int, int, int]]  # path -> (mtime_ns, size, inode)


def annotation_snapshot(folders: Iterable[str], images: set[str] | None = None) -> Snapshot:
    """Stat of every annotation-looking file (not hidden: our temp files start with a dot);
    ``images`` collects the image file names met on the way (one listing for both)."""
    out: Snapshot = {}
    for folder in folders:
        try:
            with os.scandir(folder) as it:
                for entry in it:
                    name = entry.name
                    if name.startswith("."):
                        continue
                    if not name.lower().endswith(ANNOTATION_EXTS):
                        if images is not None and is_image_name(name):
                            images.add(name)
                        continue
                    try:
                        st = entry.stat()
                    except OSError:
                        continue  # vanished between listing and stat: absent
                    out[entry.path] = (st.st_mtime_ns, st.st_size, st.st_ino)
        except OSError:
            continue  # the folder itself is gone or unreadable: its files count as absent
    return out


_Diff = tuple[Snapshot, set[str], set[str], bool]  # compared with, images seen, changed, new


def _changed_paths(before: Snapshot, now: Snapshot) -> set[str]:
    """Paths that appeared, vanished or changed between two snapshots."""
    return {p for p in now.keys() | before.keys() if now.get(p) != before.get(p)}


class FolderWatch(QObject):
    """Emits ``changed`` with the stems (file names without extension) whose annotation files
    differ from the last check."""

    changed = pyqtSignal(set)
    images_changed = pyqtSignal(set, set)  # image names added, removed since watch()
    _scanned = pyqtSignal(object)  # (generation, snapshot, seconds), from the scan thread

    def __init__(self, parent: QObject | None = None, poll_ms: int = POLL_MS) -> None:
        super().__init__(parent)
        self.folders: list[str] = []
        self.snapshot: Snapshot = {}
        self.watching = False  # the folders themselves are watched (else only the poll works)
        self._watcher = QFileSystemWatcher(self)
        self._watcher.directoryChanged.connect(self.poke)
        self._watcher.fileChanged.connect(self.poke)
        self._debounce = QTimer(self)
        self._debounce.setSingleShot(True)
        self._debounce.timeout.connect(self.check)
        self._poll = QTimer(self)
        self._poll.timeout.connect(self.check)
        self._poll_ms = poll_ms
        self._files: list[str] = []
        self._generation = 0  # bumped by watch/stop: a late scan of an old folder is dropped
        self._busy = self._again = False
        self.images: set[str] = set()
        self._images_seen: set[str] = set()
        self._scanned.connect(self._got)

    def watch(self, folders: Iterable[str]) -> None:
        """Follow ``folders`` (none: stop); the first snapshot is taken now, silently."""
        self.stop()
        self.folders = list(dict.fromkeys(os.path.abspath(f) for f in folders))
        if not self.folders:
            return
        self._watcher.addPaths(self.folders)
        self.watching = self._watched_all()
        self.images = set()  # of the first folder (the image dir), as first listed
        self.snapshot = self._snapshot(self.folders, self.images)
        self._images_seen = set(self.images)
        self._poll.start(self._poll_ms)

    def _watched_all(self) -> bool:
        watched = set(self._watcher.directories())
        return all(f in watched for f in self.folders)

    def watch_files(self, paths: Iterable[str]) -> None:
        """Also watch these files (the open image's): an in-place rewrite is seen at once."""
        if self._files:
            self._watcher.removePaths(self._files)
        self._files = [p for p in dict.fromkeys(paths) if os.path.exists(p)]
        if self._files:
            self._watcher.addPaths(self._files)

    def stop(self) -> None:
        self._generation += 1
        self._busy = self._again = False
        self._poll.stop()
        self._debounce.stop()
        for paths in (self._watcher.directories(), self._watcher.files()):
            if paths:
                self._watcher.removePaths(paths)
        self.folders, self.snapshot, self._files, self.watching = [], {}, [], False

    def poke(self, _path: str = "") -> None:
        """Something moved: check soon (a burst of events gives one check, not a backlog)."""
        if not self._debounce.isActive():
            self._debounce.start(DEBOUNCE_MS)

    def check(self) -> None:
        """Re-stat soon, in a thread; ``changed`` follows if anything did."""
        if not self.folders:
            return
        if self._busy:
            self._again = True  # one more when this one is done: a change during it counts
            return
        self._busy = True
        folders, generation = list(self.folders), self._generation
        before, seen = self.snapshot, self._images_seen  # replaced, never changed in place

        def scan() -> None:
            start = time.perf_counter()
            images: set[str] = set()
            snapshot = self._snapshot(folders, images)
            # The comparison too (O(files): 30 ms for 20,000 on the GUI thread, every poll,
            # was a stall in a held key): _got takes it when nothing replaced ``before``.
            diff = (before, seen, _changed_paths(before, snapshot), images != seen)
            try:
                self._scanned.emit((generation, snapshot, images, time.perf_counter() - start,
                                    diff))
            except RuntimeError:
                pass  # the window was closed meanwhile: nobody to tell

        threading.Thread(target=scan, name="folder-watch", daemon=True).start()

    @staticmethod
    def _snapshot(folders: list[str], images: set[str]) -> Snapshot:
        """The first folder's images go to ``images``; the others' (a save dir) do not."""
        first = annotation_snapshot(folders[:1], images)
        return {**first, **annotation_snapshot(folders[1:])}

    def _got(self, payload: tuple[int, Snapshot, set[str], float, _Diff]) -> None:
        generation, snapshot, images, seconds, (before, seen, paths, new_images) = payload
        if generation != self._generation:
            return
        self._busy = False
        self._poll.setInterval(max(self._poll_ms, int(seconds * 5000)))
        if before is self.snapshot and seen is self._images_seen:
            self._apply(snapshot, images, (paths, new_images))
        else:  # a check_now() came in between: compare with what it saw
            self._apply(snapshot, images)
        if self._again:
            self._again = False
            self.check()

    def check_now(self) -> set[str]:
        """Re-stat here and now; emits and returns the stems that appeared, changed or
        vanished (tests, and callers that must know before going on)."""
        if not self.folders:
            return set()
        images: set[str] = set()
        return self._apply(self._snapshot(self.folders, images), images)

    def _apply(self, now: Snapshot, images: set[str],
               compared: tuple[set[str], bool] | None = None) -> set[str]:
        """Take ``now`` as the folder's state and tell what changed; ``compared``: the
        changed paths and whether the images differ, worked out already (in the scan
        thread) against the current snapshot."""
        if self._files:  # a replaced file is a new inode: the watch must follow the name
            watched = set(self._watcher.files())
            missing = [p for p in self._files if p not in watched and os.path.exists(p)]
            if missing:
                self._watcher.addPaths(missing)
        before, self.snapshot = self.snapshot, now
        paths, new_images = compared if compared is not None else \
            (_changed_paths(before, now), images != self._images_seen)
        stems = {os.path.splitext(os.path.basename(p))[0] for p in paths}
        if stems:
            self.changed.emit(stems)
        if new_images:
            self._images_seen = images
            self.images_changed.emit(images - self.images, self.images - images)
        return stems
