"""One-action repairs of an annotation file, each a write through the locked path.

``remove_duplicate_relations``: a VOC file that repeats an identical relation (a script, a
merge) is rewritten with each relation once. ``restore_lost_relations``: a file another tool
saved without our relations gets them back from the history (``relations_lost.py``). Both read
the file once and replace it only if it is still those bytes (ConflictError otherwise), and
both are kept in the history like any other write.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from .dataset_listing import parse_annotation_bytes
from .dataset_saving import write_annotation
from .errors import AnnotationFileError
from .formats.voc import parse_voc
from .locked_write import FileStamp, read_current
from .relations_lost import RelationsLost, find_relations_lost, restore_relations


def _read(path: str) -> tuple[bytes, FileStamp]:
    found = read_current(path)
    if found is None:
        raise AnnotationFileError(path, "no such file")
    return found


def remove_duplicate_relations(path: str, writer: str = "window") -> list[str]:
    """Rewrite the VOC file with each repeated identical relation once; returns one line per
    repeat removed (none: the file is left as it is). Refuses a file with other faults."""
    path = os.fspath(path)
    if not path.lower().endswith(".xml"):
        return []  # a reference JSON cannot repeat a relation: its reader places or keeps each
    data, stamp = _read(path)
    problems: list[tuple[str, str]] = []
    ann = parse_voc(data, path, problems)
    repeats = [message for kind, message in problems if kind == "duplicate"]
    others = [message for kind, message in problems if kind != "duplicate"]
    if not repeats:
        return []
    if others:
        raise AnnotationFileError(path, f"has other faults to fix first: {others[0]}")
    write_annotation(path, ann, writer, stamp)
    return repeats


def restore_lost_relations(path: str, image_dirs: Sequence[str] = (),
                           image_name: str | None = None, writer: str = "restore"
                           ) -> RelationsLost | None:
    """Put back the relations another tool stripped (see ``find_relations_lost``); returns
    what was restored, or None when the file lost nothing."""
    path = os.fspath(path)
    data, stamp = _read(path)
    current = parse_annotation_bytes(data, path, image_dirs, image_name)
    lost = find_relations_lost(current, path, data, image_dirs, image_name)
    if lost is None:
        return None
    write_annotation(path, restore_relations(current, lost), writer, stamp)
    return lost
