"""COCO instances JSON, the file detector trainers read (detectron2, mmdetection,
torchvision), with our relations and robot positions under extra keys COCO readers ignore.

Written: ``images`` (``id``, ``file_name``, ``width``, ``height``, plus ``verified`` and
``robot_position`` ``{x, y, z, frame, stamp_ns}`` or null), ``annotations`` (``id``,
``image_id``, ``category_id``, ``bbox`` [x, y, w, h], ``area``, ``iscrowd`` 0, the box as a
rectangle ``segmentation``, and ``attributes`` ``{box_id, difficult}``), ``categories`` (ids
from 1 in the class file's order, labels it lacks appended in first use), and the extra keys
``predicates`` ``[{id, name}]`` and ``relationships`` ``[{id, image_id, subject_ann_id,
predicate_id, object_ann_id}]``. Ids count from 1 in image order, so unchanged data gives the
same ids on every run.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from ..errors import AnnotationFileError, ModelError
from ..model import ImageAnnotation, RobotPosition
from .common import bad_text, coordinate, image_side, load_json_bytes, short

EXTRA_KEYS = ("predicates", "relationships")


def _index(names: list[str], name: str) -> int:
    if name not in names:
        names.append(name)
    return names.index(name) + 1


def coco_document(anns: Sequence[ImageAnnotation], classes: Sequence[str],
                  predicates: Sequence[str]) -> dict[str, Any]:
    """The instances document of ``anns`` (in the order given: it fixes the ids)."""
    cats, preds = list(classes), list(predicates)
    images: list[dict[str, Any]] = []
    annotations: list[dict[str, Any]] = []
    relationships: list[dict[str, Any]] = []
    for image_id, ann in enumerate(anns, 1):
        rp = ann.robot_position
        images.append({"id": image_id, "file_name": ann.filename, "width": ann.width,
                       "height": ann.height, "verified": ann.verified,
                       "robot_position": None if rp is None else
                       {"x": rp.x, "y": rp.y, "z": rp.z, "frame": rp.frame,
                        "stamp_ns": rp.stamp_ns}})
        ann_ids = {}
        for box in ann.boxes.values():
            ann_ids[box.id] = len(annotations) + 1
            x0, y0, x1, y1 = box.rect
            annotations.append({
                "id": ann_ids[box.id], "image_id": image_id,
                "category_id": _index(cats, box.label), "bbox": [x0, y0, x1 - x0, y1 - y0],
                "area": (x1 - x0) * (y1 - y0), "iscrowd": 0,
                "segmentation": [[x0, y0, x1, y0, x1, y1, x0, y1]],
                "attributes": {"box_id": box.id, "difficult": box.difficult}})
        for rel in ann.relations.values():
            relationships.append({"id": len(relationships) + 1, "image_id": image_id,
                                  "subject_ann_id": ann_ids[rel.subject_id],
                                  "predicate_id": _index(preds, rel.predicate),
                                  "object_ann_id": ann_ids[rel.object_id]})
    return {"info": {"description": "LabelImg-Rel export (COCO instances + relationships)"},
            "images": images, "annotations": annotations,
            "categories": [{"id": i, "name": n, "supercategory": ""}
                           for i, n in enumerate(cats, 1)],
            "predicates": [{"id": i, "name": n} for i, n in enumerate(preds, 1)],
            "relationships": relationships}


@dataclass
class CocoReport:
    """What a read kept out, each named (``skipped``: whole images; ``dropped``: an annotation
    or relationship)."""
    skipped: list[str] = field(default_factory=list)
    dropped: list[str] = field(default_factory=list)


def _list(doc: dict[str, Any], key: str, path: str, required: bool = True) -> list[Any]:
    value = doc.get(key, None if required else [])
    if not isinstance(value, list):
        raise AnnotationFileError(path, f"\"{key}\" is missing or not a list (not a COCO "
                                        "instances file?)")
    return value


def _names(items: list[Any], path: str, key: str) -> dict[Any, str]:
    out: dict[Any, str] = {}
    for item in items:
        if not isinstance(item, dict) or not isinstance(item.get("name"), str) \
                or isinstance(item.get("id"), (bool, dict, list)) or item.get("id") is None:
            raise AnnotationFileError(path, f"{key}: {short(item)} is not an {{id, name}} object")
        why = bad_text(item["name"])
        if why is not None or not item["name"].strip():
            raise AnnotationFileError(path, f"{key}: name {short(item['name'])} "
                                            f"{why or 'is empty'}")
        out[item["id"]] = item["name"].strip()
    return out


def parse_coco(data: bytes, path: str) -> tuple[list[ImageAnnotation], CocoReport]:
    """Every image of a COCO instances file as an annotation, with our relationships when the
    file has them. A file that is no COCO instances document raises AnnotationFileError; a bad
    image or annotation inside one is skipped and named in the report."""
    doc = load_json_bytes(data, path)
    if not isinstance(doc, dict):
        raise AnnotationFileError(path, "expected a COCO JSON object, found "
                                        f"{type(doc).__name__}")
    cats = _names(_list(doc, "categories", path), path, "categories")
    preds = _names(_list(doc, "predicates", path, False), path, "predicates")
    report = CocoReport()
    anns: dict[Any, ImageAnnotation] = {}
    for img in _list(doc, "images", path):
        try:
            anns.update(_image(img, path, anns))
        except AnnotationFileError as exc:
            report.skipped.append(exc.reason)
    boxes: dict[Any, tuple[Any, int]] = {}
    for item in _list(doc, "annotations", path):
        try:
            boxes.update(_box(item, path, anns, cats, boxes))
        except (AnnotationFileError, ModelError) as exc:
            report.dropped.append(getattr(exc, "reason", str(exc)))
    for rel in _list(doc, "relationships", path, False):
        if not isinstance(rel, dict):
            report.dropped.append(f"relationship {short(rel)} is not an object")
            continue
        s, o = boxes.get(_key(rel.get("subject_ann_id"))), boxes.get(_key(rel.get("object_ann_id")))
        pred = preds.get(rel.get("predicate_id"))
        if s is None or o is None or pred is None or s[0] != o[0] \
                or _key(rel.get("image_id"), s[0]) != s[0]:
            report.dropped.append(f"relationship {short(rel.get('id'))}: its annotations or "
                                  "predicate are not in the file, or lie in different images")
            continue
        try:
            anns[s[0]].add_relation(s[1], pred, o[1])
        except ModelError as exc:
            report.dropped.append(f"relationship {short(rel.get('id'))}: {exc}")
    return list(anns.values()), report


def _key(raw: Any, default: Any = None) -> Any:
    return raw if isinstance(raw, (int, str)) and not isinstance(raw, bool) else default


def _image(img: Any, path: str, seen: dict[Any, ImageAnnotation]
           ) -> dict[Any, ImageAnnotation]:
    if not isinstance(img, dict) or _key(img.get("id")) is None \
            or not isinstance(img.get("file_name"), str) or not img["file_name"]:
        raise AnnotationFileError(path, f"image {short(img)}: needs an id and a file_name")
    where = f"image {short(img['id'])}"
    if img["id"] in seen:
        raise AnnotationFileError(path, f"{where}: a second image with this id")
    ann = ImageAnnotation(filename=img["file_name"],
                          width=image_side(img.get("width"), path, f"{where} width"),
                          height=image_side(img.get("height"), path, f"{where} height"),
                          verified=img.get("verified") is True)
    rp = img.get("robot_position")
    if isinstance(rp, dict):
        x, y, z = (coordinate(rp.get(k), path, f"{where} robot_position {k}", 10**9)
                   for k in "xyz")
        stamp = rp.get("stamp_ns")
        frame = rp.get("frame")
        ann.robot_position = RobotPosition(
            x, y, z, frame=frame if isinstance(frame, str) and bad_text(frame) is None else None,
            stamp_ns=stamp if isinstance(stamp, int) and not isinstance(stamp, bool)
            and -(2**63) <= stamp < 2**63 else None)
    return {img["id"]: ann}


def _box(item: Any, path: str, anns: dict[Any, ImageAnnotation], cats: dict[Any, str],
         seen: dict[Any, tuple[Any, int]]) -> dict[Any, tuple[Any, int]]:
    if not isinstance(item, dict):
        raise AnnotationFileError(path, f"annotation {short(item)} is not an object")
    where = f"annotation {short(item.get('id'))}"
    aid, image_id = _key(item.get("id")), _key(item.get("image_id"))
    if aid is None or aid in seen:
        raise AnnotationFileError(path, f"{where}: no id, or a second annotation with it")
    if image_id not in anns:
        raise AnnotationFileError(path, f"{where}: image_id {short(item.get('image_id'))} is "
                                        "not an image of the file")
    if _key(item.get("category_id")) not in cats:
        raise AnnotationFileError(path, f"{where}: category_id "
                                        f"{short(item.get('category_id'))} is not a category")
    bbox = item.get("bbox")
    if not isinstance(bbox, list) or len(bbox) != 4:
        raise AnnotationFileError(path, f"{where}: bbox is not [x, y, w, h]")
    x, y, w, h = (coordinate(v, path, f"{where} bbox") for v in bbox)
    if w <= 0 or h <= 0:
        raise AnnotationFileError(path, f"{where}: bbox has no area")
    ann = anns[image_id]
    attrs = item.get("attributes")
    attrs = attrs if isinstance(attrs, dict) else {}
    own = attrs.get("box_id")
    box_id = own if isinstance(own, int) and not isinstance(own, bool) \
        and 0 < own < 2**31 and own not in ann.boxes else None
    box = ann.add_box(cats[item["category_id"]], (x, y, x + w, y + h), box_id=box_id,
                      difficult=attrs.get("difficult") is True)
    return {aid: (image_id, box.id)}
