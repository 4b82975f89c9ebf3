"""Replacing a whole folder (a previous export) by a freshly written one, so that a kill at any
moment leaves either the old folder or the new one in place, never neither.

On Linux the two folders are exchanged in one system call, ``renameat2(RENAME_EXCHANGE)``
(through ctypes: Python has no binding): the name ``OUT`` always points at a whole export. Where
that call is missing (other systems, old kernels, file systems without it) the old folder is
renamed aside to ``.OUT.old-*`` and the new one into place: a kill between those two renames
leaves ``OUT`` missing, and :func:`recover_interrupted_swap` renames the hidden folder back at
the start of the next export.
"""

from __future__ import annotations

import ctypes
import errno
import os
import sys
import tempfile
from collections.abc import Callable

RENAME_EXCHANGE = 2  # linux/fs.h
_AT_FDCWD = -100
_UNSUPPORTED = {errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP}


def _renameat2():  # noqa: ANN202 - a ctypes function or None
    if not sys.platform.startswith("linux"):
        return None
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2  # glibc 2.28+; musl 1.2.5+
    except (OSError, AttributeError):
        return None
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    return fn


_RENAMEAT2 = _renameat2()


def exchange(a: str, b: str) -> bool:
    """Swap the two existing paths atomically; False when the platform or file system cannot
    (then nothing changed); OSError for a real failure."""
    if _RENAMEAT2 is None:
        return False
    if _RENAMEAT2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in _UNSUPPORTED:
        return False
    raise OSError(err, os.strerror(err), b)


def old_prefix(out_dir: str) -> str:
    return f".{os.path.basename(out_dir)}.old-"


def replace_folder(new: str, out_dir: str) -> str | None:
    """Put ``new`` at ``out_dir``; returns the hidden folder now holding the old content (to be
    emptied by the caller), or None when there was no old folder."""
    if not os.path.lexists(out_dir):
        os.rename(new, out_dir)
        return None
    if exchange(new, out_dir):
        return new  # ``new`` now holds the old export
    old = tempfile.mkdtemp(prefix=old_prefix(out_dir), dir=os.path.dirname(out_dir))
    os.rmdir(old)
    os.rename(out_dir, old)
    os.rename(new, out_dir)  # a kill before this line: recover_interrupted_swap undoes it
    return old


def recover_interrupted_swap(out_dir: str, is_whole: Callable[[str], bool]) -> str | None:
    """When ``out_dir`` is missing but a hidden ``.OUT.old-*`` folder that ``is_whole`` accepts
    (it holds a complete export) is beside it, a replacement was
    killed between its two renames: rename the newest such folder back. Returns it, or None."""
    out_dir = os.path.abspath(out_dir)
    if os.path.lexists(out_dir):
        return None
    parent, prefix = os.path.dirname(out_dir), old_prefix(out_dir)
    try:
        with os.scandir(parent) as it:
            found = [(e.stat(follow_symlinks=False).st_mtime, e.path) for e in it
                     if e.name.startswith(prefix) and e.is_dir(follow_symlinks=False)]
    except OSError:
        return None
    for _mtime, path in sorted(found, reverse=True):
        if is_whole(path):
            try:
                os.rename(path, out_dir)
            except OSError:
                return None
            return path
    return None
