"""Writing one image's entry of a reference JSON file, and saying what that format loses.

The reference tool appends every image it saves to one file, so a file may hold several
entries: a save replaces this image's entry (or appends it) and keeps every other entry of the
file as it is on disk at that moment (``reference_bytes`` runs under the write lock). Box
coordinates are written as they were read while a box is unchanged (``Box.read_centre``).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence

from .errors import AnnotationFileError, RefusedError
from .formats.reference import to_reference
from .locked_write import UNCHECKED, replace_annotation
from .model import ImageAnnotation


def _entries_of(old: bytes | None, path: str) -> list[object]:
    if old is None:
        return []
    try:
        raw = json.loads(old)
    except (ValueError, RecursionError):
        return []  # unreadable: only reached when the user chose to overwrite it
    if not isinstance(raw, list):  # another tool's file (labelme's object): never replaced
        raise RefusedError(path, "is not a reference JSON (a JSON object, e.g. labelme's) and "
                                 "would be replaced, losing what it holds that is no box; save "
                                 "this folder as VOC (the .xml goes beside it) or move the file")
    return raw


def reference_bytes(old: bytes | None, ann: ImageAnnotation, path: str = "") -> bytes:
    """The file's new bytes: ``old``'s entries with this image's entry replaced or appended
    (RefusedError when ``old`` is another tool's JSON)."""
    entries = _entries_of(old, path)
    new = to_reference([ann])[0]
    for i, entry in enumerate(entries):
        if isinstance(entry, dict) and isinstance(entry.get("image"), str) and \
                os.path.basename(entry["image"]) == ann.filename:
            entries[i] = new
            break
    else:
        entries.append(new)
    return _encode(entries, path)


def _encode(entries: Sequence[object], path: str) -> bytes:
    try:
        return (json.dumps(entries, indent=2) + "\n").encode("utf-8")
    except (ValueError, UnicodeEncodeError) as exc:
        raise AnnotationFileError(path, f"cannot be written: {exc}") from None


def write_reference_entry(path: str, ann: ImageAnnotation, writer: str = "window") -> None:
    """Replace this image's entry in the file at ``path`` (whatever is there now: callers
    that checked what they read use Dataset.save)."""
    replace_annotation(path, lambda old: reference_bytes(old, ann, path), UNCHECKED, writer,
                       (len(ann.boxes), len(ann.relations)))


def write_reference_copy(path: str, ann: ImageAnnotation, writer: str = "window") -> None:
    """A reference JSON holding this image alone: the user's version, kept apart from the
    dataset's file (the save dialog already asked before replacing ``path``)."""
    replace_annotation(path, _encode(to_reference([ann]), path), UNCHECKED, writer,
                       (len(ann.boxes), len(ann.relations)))


def reference_losses(ann: ImageAnnotation) -> list[str]:
    """What the reference JSON cannot hold of ``ann`` (it names boxes by label, stores no flags,
    ids, robot position or foreign elements)."""
    out = []
    counts: dict[str, int] = {}
    for box in ann.boxes.values():
        counts[box.label] = counts.get(box.label, 0) + 1
    related = {ann.boxes[i].label for r in ann.relations.values()
               for i in (r.subject_id, r.object_id)}
    for label, n in counts.items():
        if n > 1 and label in related:
            out.append(f"{n} boxes are labelled {label!r}: the reference format names relation "
                       "ends by label, so the reference tool puts them all on the last one")
    if ann.verified:
        out.append("the verified flag is not stored")
    if ann.robot_position is not None:
        out.append("the robot position is not stored")
    if any(b.difficult or b.truncated for b in ann.boxes.values()):
        out.append("difficult/truncated flags are not stored")
    if ann.extra_xml or any(b.extra_xml for b in ann.boxes.values()):
        out.append("elements from other tools are not stored")
    return out


def rounding_notes(ann: ImageAnnotation, save_format: str) -> list[str]:
    """Where a reference file's fractional coordinates do not survive the save: VOC holds whole
    pixels (every such box is rounded); in the reference format only boxes the user changed
    are written in whole pixels."""
    if save_format == "voc":
        ids = [b.id for b in ann.boxes.values() if b.rounded_from_file()]
        what = "VOC stores whole pixels, so they were rounded (by at most 0.5 px per side)"
    else:
        ids = [b.id for b in ann.boxes.values()
               if b.rounded_from_file() and b.exact_centre() is None]
        what = "they were changed, so they are written in whole pixels"
    if not ids:
        return []
    shown = ", ".join(f"#{i}" for i in ids[:8]) + (" ..." if len(ids) > 8 else "")
    return [f"{len(ids)} box(es) had fractional coordinates in the reference file ({shown}): "
            f"{what}"]
