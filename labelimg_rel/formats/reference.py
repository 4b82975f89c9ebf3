"""The reference LabelImg-Rel per-image JSON (3DRF-Pos labels): read, and write for round trips.

That format names boxes by *label* and stores box centres, often fractional. Which box a label
means is decided in ``labelimg_rel.label_resolution`` (core logic, not format). A box's centre
coordinates are kept as read (``Box.read_centre``) and written back unchanged while the user
leaves the box alone; our model holds whole pixels, so only a box the user changed is written
in whole pixels.

A file may hold several entries (the reference tool appends to one file). An entry is used only
for the image its ``image`` names: a file with no entry for the image is no annotation of it
(NoEntryError, naming the entries it holds), never another image's boxes.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from typing import Any

from ..atomic import atomic_write_text
from ..errors import AnnotationFileError, NoEntryError
from ..images import image_size
from ..label_resolution import RESOLVED_PREFIX, is_resolved_flag, resolve_relations
from ..model import ImageAnnotation
from .common import (
    bad_text,
    check_text,
    coordinate,
    load_json_bytes,
    read_file_bytes,
    short,
)

__all__ = ["RESOLVED_PREFIX", "is_resolved_flag", "parse_reference", "read_reference",
           "read_reference_single", "parse_reference_single", "to_reference",
           "write_reference", "entry_index"]

SizeLookup = Callable[[str], tuple[int, int]]


def _size_finder(path: str, image_dirs: Sequence[str]) -> SizeLookup:
    def find(image_name: str) -> tuple[int, int]:
        base = os.path.basename(image_name)
        dirs = [*image_dirs, os.path.dirname(os.path.abspath(path))]
        for folder in dirs:
            cand = os.path.join(folder, base)
            if os.path.isfile(cand):
                return image_size(cand)
        raise AnnotationFileError(
            path, f"image {base!r} not found in {', '.join(dirs)}; its size is needed "
                  "(the reference format stores none)")
    return find



def parse_reference(
    data: bytes, path: str, size_of: SizeLookup, geometry: bool = True
) -> list[ImageAnnotation]:
    """Every entry of a reference file. ``geometry=False`` resolves repeated labels by the old
    last-box rule only (kept to measure what the geometric rule changes)."""
    return [_parse_entry(entry, path, i, size_of, geometry)
            for i, entry in enumerate(_entry_list(data, path), 1)]


def _entry_list(data: bytes, path: str) -> list[Any]:
    if not data.strip():
        raise AnnotationFileError(path, "file is empty")
    doc = load_json_bytes(data, path)
    if not isinstance(doc, list):
        raise AnnotationFileError(path, "expected a JSON list of images, found "
                                        f"{type(doc).__name__}")
    return doc


def _parse_entry(entry: Any, path: str, index: int, size_of: SizeLookup,
                 geometry: bool = True) -> ImageAnnotation:
    where = f"entry {index}"
    if not isinstance(entry, dict) or not isinstance(entry.get("image"), str):
        raise AnnotationFileError(path, f"{where} is not an object with an \"image\" name")
    check_text(entry["image"], path, f"{where} image name")
    width, height = size_of(entry["image"])
    ann = ImageAnnotation(filename=os.path.basename(entry["image"]), width=width, height=height)
    boxes = entry.get("annotations", [])
    if not isinstance(boxes, list):
        raise AnnotationFileError(path, f"{where}: \"annotations\" is not a list")
    for j, item in enumerate(boxes, 1):
        what = f"{where} annotation {j}"
        if not isinstance(item, dict) or not isinstance(item.get("coordinates"), dict):
            raise AnnotationFileError(path, f"{what} has no \"coordinates\" object")
        label = item.get("label", "")
        if not isinstance(label, str) or not label.strip():
            raise AnnotationFileError(path, f"{what} has no label (a text)")
        label = check_text(label.strip(), path, f"{what} label")
        c = item["coordinates"]
        cx, cy, w, h = (coordinate(c.get(k), path, f"{what} {k}")
                        for k in ("x", "y", "width", "height"))
        if w <= 0 or h <= 0:
            raise AnnotationFileError(path, f"{what} ({label!r}) has no area: {w:g}x{h:g}")
        rect = (cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2)
        # Centres stored as floats may round a pixel past the edge; more than that is an error.
        if rect[0] < -1 or rect[1] < -1 or rect[2] > width + 1 or rect[3] > height + 1:
            # Its corners, as the VOC reader gives them, say what to fix in the file.
            raise AnnotationFileError(path, f"{what} ({label!r}) lies outside the "
                                            f"{width}x{height} image: ({rect[0]:g},{rect[1]:g})"
                                            f"-({rect[2]:g},{rect[3]:g})")
        box = ann.add_box(label, rect)
        raw = tuple(c.get(k) for k in ("x", "y", "width", "height"))
        if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw):
            box.read_centre, box.read_rect = raw, box.rect  # type: ignore[assignment]
    preds = entry.get("predicates", [])
    if not isinstance(preds, list):
        raise AnnotationFileError(path, f"{where}: \"predicates\" is not a list")
    for j, item in enumerate(preds, 1):
        what = f"{where} predicate {j}"
        if not isinstance(item, dict):
            raise AnnotationFileError(path, f"{what} is not an object")
        for key in ("subject_label", "object_label", "predicate"):
            value = item.get(key, "")
            if not isinstance(value, str):
                raise AnnotationFileError(path, f"{what}: \"{key}\" is not a text: "
                                                f"{short(value)}")
            why = bad_text(value)
            if why is not None:
                raise AnnotationFileError(path, f"{what}: \"{key}\" {why}")
    resolve_relations(ann, preds, geometry)
    return ann


def read_reference(
    path: str | os.PathLike[str], image_dirs: Sequence[str] = ()
) -> list[ImageAnnotation]:
    path = os.fspath(path)
    return parse_reference(read_file_bytes(path), path, _size_finder(path, image_dirs))


def entry_index(entries: Sequence[Any], path: str, image_name: str | None = None) -> int:
    """The index of the entry for ``image_name`` (its ``image`` names it: the same file name,
    else the same stem), or without a name, of the image with the file's stem. NoEntryError
    when no entry names it."""
    stem = os.path.splitext(os.path.basename(path))[0]
    names = [os.path.basename(e["image"]) if isinstance(e, dict) and isinstance(e.get("image"),
                                                                                 str) else None
             for e in entries]
    if image_name is not None:
        for i, name in enumerate(names):
            if name == image_name:
                return i
        stem = os.path.splitext(image_name)[0]
    for i, name in enumerate(names):
        if name is not None and os.path.splitext(name)[0] == stem:
            return i
    held = [n for n in names if n is not None]
    listed = ", ".join(repr(n) for n in held[:5]) + (f" and {len(held) - 5} more"
                                                     if len(held) > 5 else "")
    raise NoEntryError(path, f"holds no entry for {image_name or stem + '.*'!r} (its entries "
                             f"name {listed or 'no image'}); read as no annotation", held)


def parse_reference_single(data: bytes, path: str, image_dirs: Sequence[str] = (),
                              geometry: bool = True, image_name: str | None = None
                              ) -> ImageAnnotation:
    """The entry for ``image_name`` (see ``entry_index``). Only that entry is parsed and needs
    its image: the other entries' images may be elsewhere or gone."""
    entries = _entry_list(data, path)
    index = entry_index(entries, path, image_name)
    return _parse_entry(entries[index], path, index + 1, _size_finder(path, image_dirs),
                        geometry)


def read_reference_single(
    path: str | os.PathLike[str], image_dirs: Sequence[str] = (), geometry: bool = True,
    image_name: str | None = None
) -> ImageAnnotation:
    """``parse_reference_single`` of the file at ``path``."""
    path = os.fspath(path)
    return parse_reference_single(read_file_bytes(path), path, image_dirs, geometry,
                                     image_name)


def to_reference(anns: Sequence[ImageAnnotation]) -> list[dict[str, Any]]:
    out = []
    for ann in anns:
        boxes = [{"label": b.label, "coordinates": _centre(b)} for b in ann.boxes.values()]
        preds = [{"ID": str(r.id), "subject_label": ann.boxes[r.subject_id].label,
                  "object_label": ann.boxes[r.object_id].label, "predicate": r.predicate}
                 for r in ann.relations.values()]
        next_id = ann.next_relation_id()
        for k, un in enumerate(ann.unresolved):
            preds.append({"ID": str(next_id + k), "subject_label": un.subject_label,
                          "object_label": un.object_label, "predicate": un.predicate})
        out.append({"image": ann.filename, "annotations": boxes, "predicates": preds})
    return out


def _centre(box: Any) -> dict[str, float]:
    """The box's centre form: as read from its file while unchanged, else from its pixels."""
    exact = box.exact_centre()
    if exact is not None:
        return dict(zip(("x", "y", "width", "height"), exact, strict=True))
    return {"x": (box.xmin + box.xmax) / 2, "y": (box.ymin + box.ymax) / 2,
            "width": box.width, "height": box.height}


def write_reference(anns: Sequence[ImageAnnotation], path: str | os.PathLike[str]) -> None:
    atomic_write_text(path, json.dumps(to_reference(anns), indent=2) + "\n")
