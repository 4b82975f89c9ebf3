"""Atomic file writes: a crash or kill mid-save leaves the previous file whole.

The data goes to a temporary file in the destination folder (same filesystem, so the rename is
atomic), is fsynced, and only then replaces the target with ``os.replace``. The new file gets
the old one's mode and owner (or ``0o666 & ~umask`` when it is new, as ``open`` would give), so
teammates and training jobs can still read what we saved. A target with no write bit is refused:
someone made it read-only on purpose, and root would otherwise replace it silently.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
import time

from .errors import AnnotationFileError, RefusedError

TMP_SUFFIX = ".tmp"
STALE_TMP_S = 60.0  # an own temp file older than this is a leftover of a killed write
# ".<target name>.<8 random chars from mkstemp>.tmp": our own naming, nothing else matches.
_OWN_TMP = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")
_swept: set[str] = set()  # folders already cleaned of stale temp files by this process


def current_umask() -> int:
    """The process umask, read without changing it where /proc allows (no race with threads)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def new_file_mode() -> int:
    return 0o666 & ~current_umask()


def new_dir_mode() -> int:
    return 0o777 & ~current_umask()


def refuse_read_only(path: str) -> os.stat_result | None:
    """The target's stat, or None when it does not exist; RefusedError when it has no write bit."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot write: {exc.strerror or exc}") from exc
    if stat.S_ISDIR(st.st_mode):
        raise AnnotationFileError(path, "is a directory, expected a file")
    if not stat.S_ISREG(st.st_mode):
        raise RefusedError(path, "is not a regular file (a device, FIFO or socket); not replaced")
    if not st.st_mode & 0o222:
        raise RefusedError(path, f"is read-only (mode {stat.S_IMODE(st.st_mode):04o}); "
                                 "not replaced")
    return st


def sweep_stale_temp_files(folder: str, max_age_s: float = STALE_TMP_S) -> list[str]:
    """Remove temp files of our own naming left by a killed write; returns what was removed."""
    removed: list[str] = []
    now = time.time()
    try:
        with os.scandir(folder) as it:
            entries = [e for e in it if e.name.startswith(".") and e.name.endswith(TMP_SUFFIX)
                       and _OWN_TMP.match(e.name)]
    except OSError:
        return removed
    for entry in entries:
        try:
            if entry.is_file(follow_symlinks=False) and \
                    now - entry.stat(follow_symlinks=False).st_mtime > max_age_s:
                os.unlink(entry.path)
                removed.append(entry.path)
        except OSError:
            continue
    return removed


def sweep_folders(*folders: str | None) -> list[str]:
    """At the start of a command or window session: remove our own stale temp files from each
    folder it works on (once per process), so a run with nothing to write sweeps too."""
    removed: list[str] = []
    for folder in folders:
        if folder is None:
            continue
        key = os.path.abspath(folder)
        if key not in _swept and os.path.isdir(key):
            _swept.add(key)
            removed += sweep_stale_temp_files(key)
    return removed


def _apply_identity(fd: int, old: os.stat_result | None) -> None:
    """The replaced file's mode and owner on the new one, changed only where the new file
    differs (a change of mode or owner is one more journal entry the save waits for)."""
    if old is None:
        return  # created 0o666 & ~umask, as ``open`` makes a new file
    now = os.fstat(fd)
    if stat.S_IMODE(now.st_mode) != stat.S_IMODE(old.st_mode):
        os.fchmod(fd, stat.S_IMODE(old.st_mode))
    if (now.st_uid, now.st_gid) != (old.st_uid, old.st_gid):
        try:
            os.fchown(fd, old.st_uid, old.st_gid)
        except OSError:
            pass  # not ours to give away (non-root): the mode is kept, the owner becomes us


# Each process writes a target through one temp name (its pid in base 36): on ext4 a new
# random name every save lands in another block of the folder's index, each one more block
# for the fsync to commit; the same name reuses the slot the last rename freed.
_ALPHABET = "0123456789abcdefghijklmnopqrstuvwxyz"


def _own_suffix() -> str:
    n, out = os.getpid(), ""
    for _ in range(8):
        n, r = divmod(n, 36)
        out = _ALPHABET[r] + out
    return out


def _create_temp(folder: str, base: str, mode: int) -> tuple[int, str]:
    """A new temp file beside the target, named as the sweep knows our temp files; another
    writer of this process on the same target (or a leftover) gets a random name instead."""
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0) | \
        getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
    tmp = os.path.join(folder, f".{base}.{_own_suffix()}{TMP_SUFFIX}")
    try:
        return os.open(tmp, flags, mode), tmp
    except FileExistsError:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{base}.", suffix=TMP_SUFFIX)
        os.fchmod(fd, mode & ~current_umask())
        return fd, tmp


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes,
                       sync_folder: bool = True) -> int:
    """Replace ``path`` by ``data`` (see the module doc); returns the new file's mtime in ns
    (taken from the written file: a rename keeps it), for the caller's stamp. Without
    ``sync_folder`` the caller makes the rename durable (``history_sync.folder_later``)."""
    path = os.fspath(path)
    if os.path.islink(path):  # write through the link, as editors do; the link stays a link
        path = os.path.realpath(path)
    folder = os.path.dirname(os.path.abspath(path))
    old = refuse_read_only(path)
    try:
        if old is None:  # a file replaced has its folder
            os.makedirs(folder, exist_ok=True)
        fd, tmp = _create_temp(folder, os.path.basename(path), 0o666)
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot write: {exc.strerror or exc}") from exc
    if folder not in _swept:
        _swept.add(folder)
        sweep_stale_temp_files(folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            _apply_identity(fh.fileno(), old)
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
            mtime_ns = os.fstat(fh.fileno()).st_mtime_ns
        os.replace(tmp, path)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(exc, OSError):
            raise AnnotationFileError(path, f"cannot write: {exc.strerror or exc}") from exc
        raise
    if sync_folder:
        fsync_dir(folder)
    return mtime_ns


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def make_dirs(folder: str) -> None:
    """``os.makedirs`` with the umask's mode (it already is) and our error type."""
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise AnnotationFileError(folder, f"cannot create folder: {exc.strerror or exc}") from exc


def fsync_dir(folder: str) -> None:
    """Make the rename itself durable where the platform allows opening a directory."""
    try:
        dfd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)

