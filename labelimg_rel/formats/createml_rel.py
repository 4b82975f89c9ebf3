"""The reference LabelImg-Rel per-image JSON (3DRF-Pos labels): read, and write for round trips.

That format names boxes by *label* and stores box centres. Labels are resolved to box ids here,
deterministically: a label naming several boxes resolves to the last such box (as the reference
tool did, so arrows land where its annotators saw them) and the relation is flagged ambiguous; a
relation that still cannot be placed is kept as unresolved, never dropped.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from typing import Any

from ..atomic import atomic_write_text
from ..errors import AnnotationFileError
from ..images import image_size
from ..model import ImageAnnotation, UnresolvedRelation
from .common import MAX_ID, bad_text, check_text, coordinate, load_json_bytes, \
    read_file_bytes, short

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


def parse_createml_rel(
    data: bytes, path: str, size_of: SizeLookup
) -> list[ImageAnnotation]:
    if not data.strip():
        raise AnnotationFileError(path, "file is empty")
    doc = load_json_bytes(data, path)
    if not isinstance(doc, list):
        raise AnnotationFileError(path, "expected a JSON list of images, found "
                                        f"{type(doc).__name__}")
    return [_parse_entry(entry, path, i, size_of) for i, entry in enumerate(doc, 1)]


def _parse_entry(entry: Any, path: str, index: int, size_of: SizeLookup) -> ImageAnnotation:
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
            raise AnnotationFileError(path, f"{what} ({label!r}) lies outside the "
                                            f"{width}x{height} image")
        ann.add_box(label, rect)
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
        _resolve_relation(ann, item)
    return ann


def _resolve_relation(ann: ImageAnnotation, item: dict[str, Any]) -> None:
    subj_label = item.get("subject_label", "").strip()
    obj_label = item.get("object_label", "").strip()
    predicate = item.get("predicate", "").strip()
    by_label = {
        lab: [b.id for b in ann.boxes.values() if b.label == lab] for lab in (subj_label, obj_label)
    }
    subjects, objects = by_label[subj_label], by_label[obj_label]

    def unresolved(reason: str) -> None:
        ann.unresolved.append(UnresolvedRelation(subj_label, predicate, obj_label, reason))

    if not predicate:
        return unresolved("no predicate")
    if not subjects or not objects:
        missing = [lab for lab, ids in by_label.items() if not ids]
        return unresolved("no box labelled " + " or ".join(repr(m) for m in missing))
    # Prefer the last box of each label; fall back in reverse document order to the first
    # pair that makes a valid, new relation.
    for s in reversed(subjects):
        for o in reversed(objects):
            if s != o and ann.find_relation(s, predicate, o) is None:
                flag = None
                if len(subjects) > 1 or len(objects) > 1:
                    counts = ", ".join(f"{len(by_label[lab])} boxes labelled {lab!r}"
                                       for lab in dict.fromkeys((subj_label, obj_label))
                                       if len(by_label[lab]) > 1)
                    flag = f"ambiguous: {counts}; resolved to #{s} -> #{o}"
                rid = _relation_id(item.get("ID"), ann)
                ann.add_relation(s, predicate, o, relation_id=rid, flag=flag)
                return None
    return unresolved("no distinct box pair left for these labels (self or duplicate relation)")


def _relation_id(raw: Any, ann: ImageAnnotation) -> int | None:
    """The file's ID when usable; otherwise (text, out of 1..MAX_ID, taken) a new one."""
    if isinstance(raw, bool) or not isinstance(raw, (int, str)) or len(str(raw)) > 12:
        return None
    try:
        rid = int(raw)
    except ValueError:
        return None
    return rid if 0 < rid <= MAX_ID and rid not in ann.relations else None


def read_createml_rel(
    path: str | os.PathLike[str], image_dirs: Sequence[str] = ()
) -> list[ImageAnnotation]:
    path = os.fspath(path)
    return parse_createml_rel(read_file_bytes(path), path, _size_finder(path, image_dirs))


def read_createml_rel_single(
    path: str | os.PathLike[str], image_dirs: Sequence[str] = ()
) -> ImageAnnotation:
    """The entry for the image whose stem matches the file (or the only entry)."""
    path = os.fspath(path)
    entries = read_createml_rel(path, image_dirs)
    if not entries:
        raise AnnotationFileError(path, "the list names no image")
    stem = os.path.splitext(os.path.basename(path))[0]
    for ann in entries:
        if os.path.splitext(ann.filename)[0] == stem:
            return ann
    return entries[0]


def to_createml_rel(anns: Sequence[ImageAnnotation]) -> list[dict[str, Any]]:
    out = []
    for ann in anns:
        boxes = [{"label": b.label, "coordinates": {
            "x": (b.xmin + b.xmax) / 2, "y": (b.ymin + b.ymax) / 2,
            "width": b.width, "height": b.height}} for b in ann.boxes.values()]
        preds = [{"ID": str(r.id), "subject_label": ann.boxes[r.subject_id].label,
                  "object_label": ann.boxes[r.object_id].label, "predicate": r.predicate}
                 for r in ann.relations.values()]
        next_id = ann.next_relation_id()
        for k, un in enumerate(ann.unresolved):
            preds.append({"ID": str(next_id + k), "subject_label": un.subject_label,
                          "object_label": un.object_label, "predicate": un.predicate})
        out.append({"image": ann.filename, "annotations": boxes, "predicates": preds})
    return out


def write_createml_rel(anns: Sequence[ImageAnnotation], path: str | os.PathLike[str]) -> None:
    atomic_write_text(path, json.dumps(to_createml_rel(anns), indent=2) + "\n")
