"""Annotation files' bytes as annotations (any of our formats, chosen by extension), and their
box and relation counts without the model (for the history's version names)."""

from __future__ import annotations

import json
import os
from collections.abc import Sequence

from .errors import AnnotationFileError, NoEntryError
from .formats.common import load_json_bytes, read_file_bytes
from .formats.labelme import is_labelme, parse_labelme
from .formats.reference import entry_index, parse_reference_single
from .formats.voc import parse_voc, parse_xml_bytes
from .formats.yolo import CLASSES_FILE, image_of, parse_yolo, read_classes
from .images import image_size
from .model import ImageAnnotation


def parse_annotation_bytes(data: bytes, path: str, image_dirs: Sequence[str] = (),
                           image_name: str | None = None,
                           problems: list[tuple[str, str]] | None = None,
                           notes: list[str] | None = None) -> ImageAnnotation:
    """Any supported per-image file's bytes, chosen by ``path``'s extension (``problems``:
    lenient VOC). A reference JSON gives the entry naming ``image_name`` (else the file's
    stem) or raises NoEntryError; a JSON object with ``shapes`` is labelme's (what it holds
    that is no box goes to ``notes``)."""
    ext = os.path.splitext(path)[1].lower()
    if ext == ".xml":
        return parse_voc(data, path, problems)
    if ext == ".json" and data.lstrip(b"\xef\xbb\xbf \t\r\n")[:1] == b"{":
        doc = load_json_bytes(data, path)
        if is_labelme(doc):
            ann, note = parse_labelme(doc, path)
            if note and notes is not None:
                notes.append(note)
            return ann
    if ext == ".txt":
        return _parse_yolo_bytes(data, path, image_dirs, image_name)
    if ext == ".json":
        return parse_reference_single(data, path, image_dirs, image_name=image_name)
    raise AnnotationFileError(path, f"unknown annotation file type {ext!r}")


def _parse_yolo_bytes(data: bytes, path: str, image_dirs: Sequence[str],
                      image_name: str | None) -> ImageAnnotation:
    """A YOLO file read as LabelImg reads it: names from the ``classes.txt`` beside it, the
    size from its image (``image_name`` in ``image_dirs``, else found by stem)."""
    folder = os.path.dirname(os.path.abspath(path))
    classes = read_classes(os.path.join(folder, CLASSES_FILE))
    image = next((os.path.join(d, image_name) for d in image_dirs
                  if image_name and os.path.isfile(os.path.join(d, image_name))), None)
    image = image or image_of(path, image_dirs)
    width, height = image_size(image)
    ann = parse_yolo(data, path, classes, width, height, os.path.basename(image))
    ann.folder = os.path.basename(os.path.dirname(os.path.abspath(image)))
    ann.path = os.path.abspath(image)
    return ann


def load_annotation(path: str | os.PathLike[str], image_dirs: list[str] | None = None,
                    problems: list[tuple[str, str]] | None = None,
                    image_name: str | None = None,
                    notes: list[str] | None = None) -> ImageAnnotation:
    """Read any supported per-image file, chosen by its extension (``problems``: lenient VOC)."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".xml", ".json", ".txt"):
        raise AnnotationFileError(path, f"unknown annotation file type {ext!r}")
    return parse_annotation_bytes(read_file_bytes(path), path, image_dirs or [], image_name,
                                  problems, notes)


def content_counts(data: bytes, path: str) -> tuple[int, int] | None:
    """Boxes and relations in an annotation file's bytes, without building the model (for the
    history's names); None when the bytes are no annotation we can read."""
    try:
        if path.lower().endswith(".json"):
            entries = json.loads(data)
            if not isinstance(entries, list):
                return None
            try:
                entry = entries[entry_index(entries, path)]
            except NoEntryError:
                return 0, 0
            boxes, preds = entry.get("annotations", []), entry.get("predicates", [])
            return (len(boxes) if isinstance(boxes, list) else 0,
                    len(preds) if isinstance(preds, list) else 0)
        root = parse_xml_bytes(data, path)
    except (AnnotationFileError, ValueError, RecursionError):
        return None
    tags = [child.tag for child in root]
    return tags.count("object"), tags.count("relation")
