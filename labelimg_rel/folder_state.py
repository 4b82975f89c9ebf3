"""A save folder's own state: the ``.labelimg-rel`` folder, its write lock, and file stamps.

The lowest layer of check-and-replace (``locked_write.py``) and the history
(``history_store.py``): ``folder_lock(folder)`` is the exclusive advisory lock
(``fcntl.flock`` on ``<folder>/.labelimg-rel/lock``) every writer of ours holds from its stamp
check to its rename; ``FileStamp`` says which bytes a reader saw. Where ``fcntl`` does not
exist (Windows) the lock only orders this process's threads.
"""

from __future__ import annotations

import hashlib
import os
import stat
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Final

from .atomic import make_dirs
from .errors import AnnotationFileError
from .limits import MAX_ANNOTATION_BYTES, size_text

try:
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

_NOATIME = getattr(os, "O_NOATIME", 0)
STATE_DIR = ".labelimg-rel"  # per save dir: lock, history, settings
LOCK_NAME = "lock"


class _Unchecked:
    """Replace whatever is on disk (the user chose to); the replaced bytes still go to history."""

    def __repr__(self) -> str:
        return "UNCHECKED"


UNCHECKED: Final = _Unchecked()


@dataclass(frozen=True)
class FileStamp:
    """What a file was when we read it, so a save can tell whether someone else changed it.
    Two stamps name the same version when size and SHA-256 agree (mtime alone lies: a
    rewrite within the clock's resolution keeps it)."""

    mtime_ns: int
    size: int
    sha256: str

    @classmethod
    def of(cls, path: str) -> FileStamp | None:
        """The file's stamp, or None when there is no file."""
        found = read_current(path)
        return None if found is None else found[1]

    @classmethod
    def of_bytes(cls, data: bytes, mtime_ns: int = 0) -> FileStamp:
        return cls(mtime_ns, len(data), hashlib.sha256(data).hexdigest())

    def same_content(self, other: FileStamp | None) -> bool:
        return other is not None and (self.size, self.sha256) == (other.size, other.sha256)


def read_current(path: str) -> tuple[bytes, FileStamp] | None:
    """The file's bytes and their stamp, read once (so the stamp is of exactly these bytes),
    or None when there is no file. Opened non-blocking and checked on the descriptor, so a
    FIFO or device put there is refused without waiting; an oversized file is never read."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
    try:
        try:  # no access-time update: on a save it is a journal entry the rename then waits on
            fd = os.open(path, flags | _NOATIME)
        except PermissionError:  # O_NOATIME needs the file's owner: a teammate's file
            fd = os.open(path, flags)
    except FileNotFoundError:
        return None
    except OSError as exc:
        why = "is a directory, expected a file" if os.path.isdir(path) else \
            f"cannot read: {exc.strerror or exc}"
        raise AnnotationFileError(path, why) from exc
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise AnnotationFileError(path, "is not a regular file")
        if st.st_size > MAX_ANNOTATION_BYTES:  # refused by the readers too: never read
            raise AnnotationFileError(path, f"is {size_text(st.st_size)}, larger than the "
                                            f"{size_text(MAX_ANNOTATION_BYTES)} an "
                                            "annotation file may be; not read")
        chunks, left = [], MAX_ANNOTATION_BYTES + 1
        while left > 0 and (chunk := os.read(fd, min(left, max(st.st_size + 1, 1 << 16)))):
            chunks.append(chunk)
            left -= len(chunk)
        data = b"".join(chunks)
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    finally:
        os.close(fd)
    return data, FileStamp.of_bytes(data, st.st_mtime_ns)


def state_dir(folder: str) -> str:
    """The folder's ``.labelimg-rel`` (lock, history, settings); not created here."""
    return os.path.join(os.path.abspath(folder), STATE_DIR)


def make_dir_like(path: str, model: str) -> None:
    """Create folder ``path`` (and its parents) with the permissions of folder ``model``: in a
    save dir teammates share through a group, they can write the lock and the history too."""
    if os.path.isdir(path):
        return
    make_dirs(path)
    try:
        os.chmod(path, stat.S_IMODE(os.stat(model).st_mode))
    except OSError:
        pass  # not ours to change (created by a teammate meanwhile): it stays as it is


def _open_lock(key: str) -> int:
    """The lock file's descriptor; read-only when a teammate's lock file is not ours to write
    (flock needs no write access)."""
    path = os.path.join(key, LOCK_NAME)
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
    except PermissionError:
        try:
            return os.open(path, os.O_RDONLY)
        except OSError as exc:
            raise AnnotationFileError(key, f"cannot open the write lock: "
                                           f"{exc.strerror or exc}") from exc
    except OSError as exc:
        raise AnnotationFileError(key, f"cannot open the write lock: "
                                       f"{exc.strerror or exc}") from exc
    try:
        st = os.fstat(fd)
        if st.st_size == 0:  # new: as writable for the group as the folder is
            mode = 0o666 & stat.S_IMODE(os.stat(key).st_mode)
            if stat.S_IMODE(st.st_mode) != mode:  # a change of mode is a journal entry
                os.fchmod(fd, mode)
    except OSError:
        pass
    return fd


_thread_locks: dict[str, threading.RLock] = {}
_held: threading.local = threading.local()
_guard = threading.Lock()


@contextmanager
def folder_lock(folder: str) -> Iterator[None]:
    """Hold the folder's write lock: other processes (flock) and other threads of this one
    wait. Re-entrant within one thread (flock is per open file, so a nested take would
    deadlock against itself)."""
    key = state_dir(folder)
    with _guard:
        rlock = _thread_locks.setdefault(key, threading.RLock())
    with rlock:
        depth: dict[str, int] = getattr(_held, "depth", None) or {}
        _held.depth = depth
        if depth.get(key):
            depth[key] += 1
            try:
                yield
            finally:
                depth[key] -= 1
            return
        make_dir_like(key, os.path.dirname(key))
        fd = _open_lock(key)
        try:
            if fcntl is not None:
                fcntl.flock(fd, fcntl.LOCK_EX)
            depth[key] = 1
            try:
                yield
            finally:
                depth[key] = 0
        finally:
            os.close(fd)  # closing releases the flock
