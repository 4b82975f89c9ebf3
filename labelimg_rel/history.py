"""Every version of an annotation file that a writer of ours wrote or replaced, kept per folder.

Layout (in the annotation file's own folder, the save dir, never the image folder unless that
is the save dir)::

    <save_dir>/.labelimg-rel/history/<stem>/<n>_<UTC time>_<writer>_b<boxes>_r<relations>_<sha>.ext

The name carries everything a listing shows (no index file to lose or race on): ``n`` counts up
per stem and is the version's number for ``restore`` (stable while newer versions come);
``writer`` is window / suggest / propagate / convert / import / restore, or ``outside`` for
bytes found on disk that no writer of ours wrote (LabelImg, a script, a file from before the
history) and that were kept because a writer of ours was about to replace them; ``sha`` is the
first 12 hex digits of the bytes' SHA-256. Everything here runs under the folder's write lock
(``locked_write.folder_lock``), taken by ``replace_annotation``.

Bounds: at most ``max_versions`` per file (default 50) and ``max_bytes`` for the folder's whole
history (default 200 MB), pruned oldest first; the newest version of a file is never pruned.
Set them per folder with ``set_limits`` (``labelimg-rel history DIR --keep N --max-mb M`` writes
``.labelimg-rel/history.json``), or for a process with the environment variables
``LABELIMG_REL_HISTORY_VERSIONS`` / ``LABELIMG_REL_HISTORY_MB`` (they win; 0 versions turns the
history off).

API for the window: ``versions(path)`` newest first, ``read_version(path, n)``,
``parse_version(path, n, image_dirs)`` (the version as an annotation, e.g. for an undo step) and
``restore_version(path, n, expected)`` (a write through the locked path, recorded as
``restore``).
"""

from __future__ import annotations

from collections.abc import Sequence

from .annotation_bytes import parse_annotation_bytes
from .folder_state import UNCHECKED, FileStamp, _Unchecked
from .history_store import (
    DEFAULT_BYTES,
    DEFAULT_VERSIONS,
    ENV_MB,
    ENV_VERSIONS,
    OUTSIDE,
    HistoryLimits,
    Version,
    history_root,
    limits_for,
    read_version,
    set_limits,
    version,
    versions,
)
from .locked_write import replace_annotation
from .model import ImageAnnotation

__all__ = ["DEFAULT_BYTES", "DEFAULT_VERSIONS", "ENV_MB", "ENV_VERSIONS", "OUTSIDE",
           "HistoryLimits", "Version", "history_root", "limits_for", "parse_version",
           "read_version", "restore_version", "set_limits", "version", "versions"]


def parse_version(path: str, index: int, image_dirs: Sequence[str] = (),
                  image_name: str | None = None) -> ImageAnnotation:
    """Version ``index`` of ``path`` as an annotation (read as ``path`` itself would be;
    AnnotationFileError, or NoEntryError for a reference file without this image's entry)."""
    return parse_annotation_bytes(read_version(path, index), path, image_dirs, image_name)


def restore_version(path: str, index: int,
                    expected: FileStamp | None | _Unchecked = UNCHECKED) -> FileStamp:
    """Put version ``index`` back as the file (a write recorded as ``restore``). ``expected``:
    what the caller saw of the file (ConflictError when it changed since)."""
    return replace_annotation(path, read_version(path, index), expected, "restore")
