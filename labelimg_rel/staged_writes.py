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
from .errors import AnnotationFileError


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

    def __init__(self, out_dir: str) -> None:
        self.out_dir = os.path.abspath(out_dir)
        self.files: list[str] = []  # relative paths, in write order
        self.tmp = ""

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
            for rel in self.files:
                src, dst = os.path.join(self.tmp, rel), os.path.join(self.out_dir, rel)
                os.makedirs(os.path.dirname(dst), exist_ok=True)
                try:
                    os.chmod(src, stat.S_IMODE(os.stat(dst).st_mode))  # a replaced file's mode
                except FileNotFoundError:
                    pass
                os.replace(src, dst)
        except OSError as exc:
            raise AnnotationFileError(exc.filename or self.out_dir,
                                      f"cannot write: {exc.strerror or exc}") from exc
