"""Check-and-replace as one step: the one way every writer of ours replaces an annotation file.

Two writers that each check "is the file still what I read?" and then rename their version over
it can both pass the check and one silently wins. So the check and the rename happen under one
advisory lock, ``<folder>/.labelimg-rel/lock`` (``fcntl.flock``, exclusive), taken by the
window's save (``Dataset.save``), ``suggest --write``, ``propagate``, ``convert``, ``import vg``
and ``history --restore``: of two writers holding stamps of the same bytes, exactly one wins and
the other gets ConflictError. The history (``history.py``) is written under the same lock, so
what a writer replaced is kept before it is gone.

API:

- ``FileStamp.of(path)`` / ``FileStamp.of_bytes(data)``: what a file was when it was read.
- ``replace_annotation(path, data, expected, writer) -> FileStamp``: ``expected`` is the stamp
  of what the caller read (None: there was no file), or ``UNCHECKED`` when the user chose to
  replace whatever is there ("Keep mine", ``--overwrite``). ``data`` may be a function of the
  bytes on disk (None when absent), run under the lock: a reference JSON keeps the other
  images' entries of the file as it is at that moment.
- ``folder_lock(folder)``: the lock itself, for code that must hold it over several steps.

Where ``fcntl`` does not exist (Windows) the lock only orders this process's threads: the
check still refuses what it sees changed, only the race between processes is back. Locks on NFS
work where the kernel supports flock over NFS (Linux since 2.6.12). Other tools (LabelImg,
scripts) do not take the lock; what our writers replace of theirs is kept in the history.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from . import history_sync
from .atomic import atomic_write_bytes, refuse_read_only
from .errors import ConflictError
from .folder_state import (
    STATE_DIR,
    UNCHECKED,
    FileStamp,
    _Unchecked,
    folder_lock,
    read_current,
    state_dir,
)
from .history_store import keep_replaced, limits_for, record_written

__all__ = ["STATE_DIR", "UNCHECKED", "WRITERS", "FileStamp", "folder_lock", "read_current",
           "replace_annotation", "same_version", "state_dir"]

WRITERS = ("window", "suggest", "propagate", "convert", "import", "restore")


def same_version(expected: FileStamp | None, now: FileStamp | None) -> bool:
    if expected is None or now is None:
        return expected is now
    return expected.same_content(now)


def replace_annotation(path: str | os.PathLike[str],
                       data: bytes | Callable[[bytes | None], bytes],
                       expected: FileStamp | None | _Unchecked, writer: str,
                       counts: tuple[int, int] | None = None) -> FileStamp:
    """Write ``data`` to ``path`` if the file is still ``expected``; both in one locked step.

    Raises ConflictError (nothing written) when the bytes on disk are not the expected ones,
    including a file that exists now but did not when it was read; AnnotationFileError /
    RefusedError as ``atomic_write_bytes`` does. The replaced bytes (when the history does not
    already hold them) and the new ones go to the folder's history, as written by ``writer``
    (``counts``: the new version's boxes and relations, else counted from ``data``); the
    replaced bytes are kept before they are replaced (a history that cannot be written is
    logged, not fatal). Returns the new file's stamp.
    """
    if not writer.isascii() or not writer.isalpha() or not writer.islower():
        raise ValueError(f"writer must be a lower-case word (the history's names carry it), "
                         f"not {writer!r}")
    path = os.fspath(path)
    if os.path.islink(path):  # the link stays a link; its target is the file replaced
        path = os.path.realpath(path)
    folder = os.path.dirname(os.path.abspath(path))
    with folder_lock(folder):
        found = read_current(path)
        old_bytes, now = (None, None) if found is None else found
        if not isinstance(expected, _Unchecked) and not same_version(expected, now):
            if now is None:
                why = "was deleted since it was read"
            elif expected is None:
                why = ("was created by another program or annotator since this writer found "
                       "no file there")
            else:
                why = "changed on disk since it was read (another program or annotator saved it)"
            raise ConflictError(path, f"{why}; not overwritten")
        new = data(old_bytes) if callable(data) else data
        refuse_read_only(path)  # before the history keeps anything of a write that cannot be
        limits = limits_for(folder)
        if old_bytes is not None and now is not None and old_bytes != new:
            keep_replaced(path, old_bytes, now.sha256, limits)
        stamp = FileStamp.of_bytes(new, atomic_write_bytes(path, new, sync_folder=False))
        # Kept under the same hold of the lock: the history lists versions in the order they
        # were written, whoever wrote them. Its fsync and the folder's (the rename's
        # durability) follow in one turn of the worker, off the save's path.
        if not record_written(path, new, writer, counts, stamp.sha256, limits, (folder,)):
            history_sync.folder_later(folder)
        return stamp
