"""All-or-nothing writes of many files into one folder (``import vg``, ``demo``).

Every file is first written into a hidden sibling folder ``.OUT.partial-*`` (same file system,
so moving a file in is a rename that needs no space). Only when all are written are they
renamed into place; a failure before that (a name too long, a full disk) removes the sibling
and leaves ``OUT`` exactly as it was, so the same command can simply be run again. A sibling
left by a killed run is removed by :func:`sweep_stale_partials` once it is a minute old.
"""

from __future__ import annotations

import os
import shutil
import stat
import tempfile
import time

from .atomic import STALE_TMP_S, new_dir_mode, refuse_read_only
from .errors import AnnotationFileError, ConflictError
from .folder_state import folder_lock, read_current
from .history_store import keep_replaced, record_written


def partial_prefix(out_dir: str) -> str:
    return f".{os.path.basename(os.path.abspath(out_dir))}.partial-"


def sweep_stale_partials(out_dir: str) -> None:
    """Remove ``.OUT.partial-*`` folders a killed run left beside ``out_dir`` (over a minute
    old: a run in progress is never touched)."""
    parent, prefix = os.path.dirname(os.path.abspath(out_dir)), partial_prefix(out_dir)
    try:
        with os.scandir(parent) as it:
            stale = [e.path for e in it if e.name.startswith(prefix)
                     and e.is_dir(follow_symlinks=False)
                     and time.time() - e.stat(follow_symlinks=False).st_mtime > STALE_TMP_S]
    except OSError:
        return
    for folder in stale:
        shutil.rmtree(folder, ignore_errors=True)


class StagedFolder:
    """``with StagedFolder(out) as stage: write_voc(ann, stage.path("a.xml"))``; on a clean
    exit the files are moved into ``out`` (created if missing), on an error nothing is left."""

    def __init__(self, out_dir: str, writer: str | None = None, replace: bool = True) -> None:
        self.out_dir = os.path.abspath(out_dir)
        self.files: list[str] = []  # relative paths, in write order
        self.tmp = ""
        # With a writer the move into place is one locked step with the check (``replace``
        # False: a file that appeared meanwhile is not replaced but listed in ``conflicts``)
        # and every file is kept in the folder's history, as any writer of ours does.
        self.writer, self.replace = writer, replace
        self.conflicts: list[ConflictError] = []

    def __enter__(self) -> StagedFolder:
        parent = os.path.dirname(self.out_dir)
        try:
            os.makedirs(parent, exist_ok=True)
            sweep_stale_partials(self.out_dir)
            self.tmp = tempfile.mkdtemp(prefix=partial_prefix(self.out_dir), dir=parent)
            os.chmod(self.tmp, new_dir_mode())
        except OSError as exc:
            raise AnnotationFileError(self.out_dir, f"cannot write: {exc.strerror or exc}; "
                                                    "nothing written") from exc
        return self

    def path(self, rel: str) -> str:
        """Where to write ``rel`` now (inside the hidden sibling)."""
        full = os.path.join(self.tmp, rel)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        self.files.append(rel)
        return full

    def __exit__(self, kind: type[BaseException] | None, exc: BaseException | None,
                 tb: object) -> None:
        try:
            if kind is None:
                self._commit()
        finally:
            shutil.rmtree(self.tmp, ignore_errors=True)

    def _commit(self) -> None:
        for rel in self.files:  # refused before anything moves: a read-only file stays
            refuse_read_only(os.path.join(self.out_dir, rel))
        try:
            os.makedirs(self.out_dir, exist_ok=True)
        except OSError as exc:
            raise AnnotationFileError(exc.filename or self.out_dir,
                                      f"cannot write: {exc.strerror or exc}") from exc
        if self.writer is None:
            self._move()
            return
        with folder_lock(self.out_dir):
            self._move()

    def _move(self) -> None:
        try:
            for rel in self.files:
                src, dst = os.path.join(self.tmp, rel), os.path.join(self.out_dir, rel)
                if self.writer is not None and not self._checked(src, dst):
                    continue
                os.makedirs(os.path.dirname(dst), exist_ok=True)
                try:
                    os.chmod(src, stat.S_IMODE(os.stat(dst).st_mode))  # a replaced file's mode
                except FileNotFoundError:
                    pass
                data = self._bytes(src) if self.writer is not None else None
                os.replace(src, dst)
                if data is not None and self.writer is not None:
                    record_written(dst, data, self.writer)
        except OSError as exc:
            raise AnnotationFileError(exc.filename or self.out_dir,
                                      f"cannot write: {exc.strerror or exc}") from exc

    def _checked(self, src: str, dst: str) -> bool:
        """Under the lock: may ``src`` replace ``dst``? What it replaces is kept first."""
        found = read_current(dst)
        if found is not None and not self.replace:
            self.conflicts.append(ConflictError(dst, "was created by another program or "
                                                     "annotator since this writer found no "
                                                     "file there; not overwritten"))
            return False
        if found is not None and found[0] != self._bytes(src):
            keep_replaced(dst, found[0])
        return True

    @staticmethod
    def _bytes(path: str) -> bytes:
        with open(path, "rb") as fh:
            return fh.read()
