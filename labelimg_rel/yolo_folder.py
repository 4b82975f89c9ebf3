"""A folder of YOLO files as annotations: the class list, each file's image (YOLO stores no
size), and writing a folder's files through the locked, history-keeping writer.

A folder the window saves in YOLO (``save_yolo``) gets LabelImg's files: ``<stem>.txt`` with the
boxes and ``classes.txt`` in its order, a new label appended. What YOLO cannot hold (relations,
the verified and difficult flags, the robot position) is not dropped: the image's whole
annotation goes into the folder's history as a version of ``<stem>.xml`` (``labelimg-rel history
DIR/<stem>.xml --restore N`` writes it back) before the ``.txt`` is replaced, and a save whose
history cannot take it (history off, unwritable) is refused instead.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Sequence

from . import history_sync
from .atomic import atomic_write_text
from .errors import AnnotationFileError, RefusedError
from .folder_state import folder_lock
from .formats.common import read_file_bytes
from .formats.voc import voc_file_bytes
from .formats.yolo import CLASSES_FILE, image_of, parse_yolo, read_classes, yolo_text
from .history_store import limits_for, record_written, versions
from .images import image_size
from .locked_write import FileStamp, _Unchecked, replace_annotation
from .model import ImageAnnotation


def yolo_files(folder: str) -> list[str]:
    """The YOLO ``.txt`` files of ``folder`` (``classes.txt`` is the class list, not a file)."""
    with os.scandir(folder) as it:
        names = [e.name for e in it if e.name.lower().endswith(".txt")
                 and e.name != CLASSES_FILE and not e.name.startswith(".") and e.is_file()]
    return [os.path.join(folder, n) for n in sorted(names)]


def class_list(folder: str, classes_file: str | None = None) -> list[str]:
    """The class names: ``classes_file`` when given, else ``classes.txt`` in ``folder``."""
    path = classes_file or os.path.join(folder, CLASSES_FILE)
    if not os.path.lexists(path):
        raise AnnotationFileError(path, "not found: YOLO files name classes by index; give "
                                        "the names with --classes")
    return read_classes(path)


def load_yolo(path: str, classes: Sequence[str], image_dirs: Sequence[str] = (),
              image: str | None = None) -> ImageAnnotation:
    """One YOLO file as an annotation of its image (found by stem unless ``image``)."""
    image = image or image_of(path, image_dirs)
    width, height = image_size(image)
    ann = parse_yolo(read_file_bytes(path), path, classes, width, height,
                     os.path.basename(image))
    ann.folder = os.path.basename(os.path.dirname(os.path.abspath(image)))
    ann.path = os.path.abspath(image)
    return ann


def write_yolo(path: str, ann: ImageAnnotation, classes: list[str], writer: str,
               expected: FileStamp | None | _Unchecked) -> FileStamp:
    """The image's YOLO file through the locked writer (history and conflict checks apply);
    ``classes`` grows by any new label, for the caller to write with ``write_classes``."""
    data = yolo_text(ann, classes).encode("utf-8")
    return replace_annotation(path, data, expected, writer, (len(ann.boxes), 0))


def write_classes(folder: str, classes: Sequence[str]) -> str:
    path = os.path.join(folder, CLASSES_FILE)
    atomic_write_text(path, "".join(f"{c}\n" for c in classes))
    return path


def yolo_save_losses(ann: ImageAnnotation) -> list[str]:
    """What a YOLO file cannot hold of ``ann`` (empty: the ``.txt`` holds all of it)."""
    out = []
    if ann.relations:
        out.append(f"{len(ann.relations)} relation(s)")
    if ann.verified:
        out.append("the verified flag")
    difficult = sum(1 for b in ann.boxes.values() if b.difficult)
    if difficult:
        out.append(f"the difficult flag of {difficult} box(es)")
    if ann.robot_position is not None:
        out.append("the robot position")
    return out


def kept_as(path: str) -> str:
    """The history name under which a YOLO save keeps what its ``.txt`` cannot hold."""
    return os.path.splitext(path)[0] + ".xml"


def save_yolo(path: str, ann: ImageAnnotation, expected: FileStamp | None | _Unchecked,
              writer: str, image_dir: str | None = None) -> FileStamp:
    """Write ``ann`` as the YOLO file ``path`` and keep ``classes.txt`` beside it in step, in
    one locked step after the conflict check (ConflictError: nothing written). The class order
    is the folder's ``classes.txt`` (else the one in ``image_dir``, where LabelImg may have
    left it), new labels appended. When ``ann`` holds what YOLO cannot, it is kept first in the
    history as ``kept_as(path)``; RefusedError (nothing written) when the history cannot."""
    folder = os.path.dirname(os.path.abspath(path))
    with folder_lock(folder):
        def data(_old: bytes | None) -> bytes:  # runs once the file is known unchanged
            if yolo_save_losses(ann):
                _keep_in_history(path, ann, writer)
            classes = _folder_classes(folder, image_dir)
            grown = list(classes)
            text = yolo_text(ann, grown)
            if grown != classes or not os.path.lexists(os.path.join(folder, CLASSES_FILE)):
                write_classes(folder, grown)  # before the file whose indices need it
            return text.encode("utf-8")
        return replace_annotation(path, data, expected, writer, (len(ann.boxes), 0))


def _folder_classes(folder: str, image_dir: str | None) -> list[str]:
    for where in dict.fromkeys([folder] + ([os.path.abspath(image_dir)] if image_dir else [])):
        if os.path.lexists(os.path.join(where, CLASSES_FILE)):
            return class_list(where)  # an unreadable list refuses the save (never replaced)
    return []


def _keep_in_history(path: str, ann: ImageAnnotation, writer: str) -> None:
    xml = kept_as(path)
    data = voc_file_bytes(ann, xml)
    if limits_for(os.path.dirname(os.path.abspath(path))).max_versions <= 0:
        raise RefusedError(path, "YOLO cannot hold this image's "
                                 f"{', '.join(yolo_save_losses(ann))}, and this folder's "
                                 "history is off, so they would be lost; save the folder as "
                                 "VOC, or turn the history on (labelimg-rel history DIR --keep "
                                 "50)")
    record_written(xml, data, writer, (len(ann.boxes), len(ann.relations)))
    sha = hashlib.sha256(data).hexdigest()[:12]
    kept = versions(xml)
    if not kept or kept[0].sha != sha:
        raise RefusedError(path, "YOLO cannot hold this image's "
                                 f"{', '.join(yolo_save_losses(ann))}, and the folder's "
                                 "history could not keep them (see the log); save the folder "
                                 "as VOC, or make its .labelimg-rel folder writable")
    history_sync.make_durable(kept[0].path)  # once the .txt is written, the only copy
