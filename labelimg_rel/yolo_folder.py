"""A folder of YOLO files as annotations: the class list, each file's image (YOLO stores no
size), and writing a folder's files through the locked, history-keeping writer."""

from __future__ import annotations

import os
from collections.abc import Sequence

from .atomic import atomic_write_text
from .errors import AnnotationFileError
from .formats.common import read_file_bytes
from .formats.yolo import CLASSES_FILE, image_of, parse_yolo, read_classes, yolo_text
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
