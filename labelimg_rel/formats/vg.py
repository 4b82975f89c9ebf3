"""Visual Genome JSON: build the export files from annotations, and read VG folders back.

Conventions (from the VG data, its python driver and Scene-Graph-Benchmark's loader): object and
relationship ids are unique across the whole export; every file lists the images in the same
order; objects carry exactly ``object_id, x, y, w, h, names, synsets`` (the driver rejects extra
keys); relationship ends use the v1.2 ``name`` spelling.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from ..errors import AnnotationFileError, ModelError
from ..model import Box, ImageAnnotation, RobotPosition
from .common import MAX_SIDE, bad_text, coordinate, load_json_bytes, read_file_bytes, short

VG_FILES = ("image_data.json", "objects.json", "relationships.json", "scene_graphs.json",
            "synsets.json")


@dataclass
class VGImage:
    image_id: int
    file_name: str
    url: str
    ann: ImageAnnotation


def _vg_object(box: Box, object_id: int) -> dict[str, Any]:
    return {"object_id": object_id, "x": box.xmin, "y": box.ymin, "w": box.width,
            "h": box.height, "names": [box.label], "synsets": []}


def _end(obj: dict[str, Any]) -> dict[str, Any]:
    return {"object_id": obj["object_id"], "x": obj["x"], "y": obj["y"], "w": obj["w"],
            "h": obj["h"], "name": obj["names"][0], "synsets": []}


def _robot(pos: RobotPosition | None) -> dict[str, Any] | None:
    if pos is None:
        return None
    return {"x": pos.x, "y": pos.y, "z": pos.z, "stamp_ns": pos.stamp_ns}


def build_vg(images: Iterable[VGImage]) -> dict[str, list[Any]]:
    """The five VG files as Python lists, ids assigned in image order."""
    out: dict[str, list[Any]] = {name: [] for name in VG_FILES}
    next_obj = next_rel = 1
    for img in images:
        ann = img.ann
        out["image_data.json"].append({
            "image_id": img.image_id, "url": img.url, "width": ann.width, "height": ann.height,
            "coco_id": None, "flickr_id": None, "file_name": img.file_name,
            "robot_position": _robot(ann.robot_position)})
        objs: dict[int, dict[str, Any]] = {}
        ends: dict[int, dict[str, Any]] = {}  # one end dict per object, shared by its relations
        for box in ann.boxes.values():
            objs[box.id] = _vg_object(box, next_obj)
            ends[box.id] = _end(objs[box.id])
            next_obj += 1
        rels, graph_rels = [], []
        for rel in ann.relations.values():
            s, o = objs[rel.subject_id], objs[rel.object_id]
            rels.append({"relationship_id": next_rel, "predicate": rel.predicate, "synsets": [],
                         "subject": ends[rel.subject_id], "object": ends[rel.object_id]})
            graph_rels.append({"relationship_id": next_rel, "predicate": rel.predicate,
                               "synsets": [], "subject_id": s["object_id"],
                               "object_id": o["object_id"]})
            next_rel += 1
        out["objects.json"].append({"image_id": img.image_id, "objects": list(objs.values())})
        out["relationships.json"].append({"image_id": img.image_id, "relationships": rels})
        out["scene_graphs.json"].append({"image_id": img.image_id,
                                         "objects": list(objs.values()),
                                         "relationships": graph_rels})
    return out


# ---- import --------------------------------------------------------------------------------

@dataclass
class ImportReport:
    images: int = 0
    boxes: int = 0
    relations: int = 0
    skipped_images: list[str] = field(default_factory=list)  # "image 7: no size"
    dangling: list[str] = field(default_factory=list)  # "image 3 relationship 12: ..."

    @property
    def problems(self) -> int:
        return len(self.skipped_images) + len(self.dangling)


def _load_json(folder: str, name: str, kind: type = list) -> Any:
    """A VG file, which must hold a JSON ``kind`` (a list for every file we read)."""
    path = os.path.join(folder, name)
    doc = load_json_bytes(read_file_bytes(path), path)
    if not isinstance(doc, kind):
        raise AnnotationFileError(path, f"expected a JSON {kind.__name__}, found "
                                        f"{type(doc).__name__}")
    return doc


def _key(value: Any) -> int | str | None:
    """An image or object id usable as a dict key (VG uses integers; text is tolerated)."""
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        return None
    return value


def _obj_id(obj: dict[str, Any]) -> Any:
    return obj.get("object_id", obj.get("id"))


def _obj_name(obj: dict[str, Any]) -> str:
    names = obj.get("names")
    if isinstance(names, list) and names:
        return names[0] if isinstance(names[0], str) else ""
    name = obj.get("name", "")
    return name.strip() if isinstance(name, str) else ""


class _Skip(Exception):
    """This image cannot be imported; the message says why."""


def _entries(folder: str) -> list[tuple[Any, Any, Any]]:
    """(image id, objects, relationships) per image, from either VG layout."""
    if os.path.exists(os.path.join(folder, "scene_graphs.json")):
        return [(g.get("image_id"), g.get("objects", []), g.get("relationships", []))
                if isinstance(g, dict) else (None, g, None)
                for g in _load_json(folder, "scene_graphs.json")]
    if os.path.exists(os.path.join(folder, "objects.json")):
        objects: dict[Any, Any] = {}
        entries: list[tuple[Any, Any, Any]] = []
        for o in _load_json(folder, "objects.json"):
            iid = _key(o.get("image_id")) if isinstance(o, dict) else None
            if iid is None:
                entries.append((None, o, None))  # reported as skipped below
            else:
                objects[iid] = o.get("objects", [])
        rels: dict[Any, Any] = {}
        if os.path.exists(os.path.join(folder, "relationships.json")):
            for r in _load_json(folder, "relationships.json"):
                iid = _key(r.get("image_id")) if isinstance(r, dict) else None
                if iid is not None:
                    rels[iid] = r.get("relationships", [])
        return entries + [(iid, objs, rels.get(iid, [])) for iid, objs in objects.items()]
    raise AnnotationFileError(folder, "no scene_graphs.json or objects.json here")


def read_vg(folder: str) -> tuple[list[ImageAnnotation], ImportReport]:
    """Per-image annotations from a VG folder: scene_graphs.json, or objects + relationships.

    A whole file that is not the expected JSON is an AnnotationFileError; an image whose entry
    is malformed (wrong types, bad names, numbers out of range) is skipped with a reason.
    """
    if not os.path.isdir(folder):
        raise AnnotationFileError(folder, "is not a folder")
    meta: dict[Any, dict[str, Any]] = {}
    if os.path.exists(os.path.join(folder, "image_data.json")):
        for d in _load_json(folder, "image_data.json"):
            if isinstance(d, dict) and _key(d.get("image_id")) is not None:
                meta.setdefault(d["image_id"], d)
    report = ImportReport()
    anns: list[ImageAnnotation] = []
    for image_id, objs, rels in _entries(folder):
        key = _key(image_id)
        try:
            if key is None:
                raise _Skip(f"image {short(image_id)}: not an entry with an integer image_id")
            ann = _read_image(key, meta.get(key, {}), objs, rels, report)
        except _Skip as exc:
            report.skipped_images.append(str(exc))
            continue
        report.images += 1
        report.boxes += len(ann.boxes)
        report.relations += len(ann.relations)
        anns.append(ann)
    return anns, report


def _file_name(image_id: Any, info: dict[str, Any]) -> str:
    """The image's name as the file gives it (the caller makes it safe to write under)."""
    raw = info.get("file_name") or os.path.basename(str(info.get("url") or "")) or \
        f"{image_id}.jpg"
    if not isinstance(raw, str):
        raise _Skip(f"image {image_id}: file_name {short(raw)} is not a text")
    why = bad_text(raw)
    if why is not None:
        raise _Skip(f"image {image_id}: file_name {why}")
    return raw


def _read_image(image_id: Any, info: dict[str, Any], objs: Any, rels: Any,
                report: ImportReport) -> ImageAnnotation:
    name = _file_name(image_id, info)
    where = f"image {image_id} ({name})"
    width, height = info.get("width"), info.get("height")
    if any(isinstance(v, bool) or not isinstance(v, int) or not 0 < v <= MAX_SIDE
           for v in (width, height)):
        raise _Skip(f"{where}: no usable width/height in image_data.json "
                    f"({short(width)} x {short(height)})")
    if not isinstance(objs, list) or not isinstance(rels or [], list):
        raise _Skip(f"{where}: \"objects\" and \"relationships\" must be lists")
    ann = ImageAnnotation(filename=name, width=width, height=height)
    ann.robot_position = _robot_position(info.get("robot_position"))
    local: dict[Any, int] = {}
    for obj in objs:
        if not isinstance(obj, dict):
            raise _Skip(f"{where}: object {short(obj)} is not a JSON object")
        oid, label = _key(_obj_id(obj)), _obj_name(obj) or "object"
        why = bad_text(label)
        if oid is None or why is not None:
            raise _Skip(f"{where}: object {short(_obj_id(obj))}: "
                        + (f"name {why}" if why else "no integer object_id"))
        try:
            x, y, w, h = (coordinate(obj.get(k), name, k) for k in "xywh")
            box = ann.add_box(label, (x, y, x + w, y + h))
        except (AnnotationFileError, ModelError) as exc:
            reason = exc.reason if isinstance(exc, AnnotationFileError) else str(exc)
            raise _Skip(f"{where}: bad object {short(oid)}: {reason}") from None
        local[oid] = box.id
    for rel in rels or []:
        _read_relationship(ann, rel, local, where, report)
    return ann


def _robot_position(rp: Any) -> RobotPosition | None:
    if not isinstance(rp, dict) or not all(
            isinstance(rp.get(k), (int, float)) and not isinstance(rp.get(k), bool)
            and abs(rp[k]) < 1e300 and rp[k] == rp[k] for k in "xyz"):
        return None
    stamp = rp.get("stamp_ns")
    stamp_ok = isinstance(stamp, int) and not isinstance(stamp, bool) and -(2**63) <= stamp < 2**63
    return RobotPosition(float(rp["x"]), float(rp["y"]), float(rp["z"]),
                         stamp_ns=stamp if stamp_ok else None)


def _read_relationship(ann: ImageAnnotation, rel: Any, local: dict[Any, int], where: str,
                       report: ImportReport) -> None:
    if not isinstance(rel, dict):
        report.dangling.append(f"{where}: relationship {short(rel)} is not a JSON object")
        return
    rid = rel.get("relationship_id", rel.get("id"))

    def end(kind: str) -> Any:
        ref = rel.get(f"{kind}_id")
        if ref is None and isinstance(rel.get(kind), dict):
            ref = _obj_id(rel[kind])
        return _key(ref)

    subj, obj = end("subject"), end("object")
    if subj not in local or obj not in local:
        missing = [short(x) for x in (subj, obj) if x not in local]
        report.dangling.append(f"{where} relationship {short(rid)}: object id "
                               f"{', '.join(missing)} not in the image")
        return
    predicate = rel.get("predicate", "")
    why = bad_text(predicate) if isinstance(predicate, str) else "is not a text"
    if why is not None:
        report.dangling.append(f"{where} relationship {short(rid)}: predicate {why}")
        return
    try:
        ann.add_relation(local[subj], predicate.strip(), local[obj])
    except ModelError as exc:
        report.dangling.append(f"{where} relationship {short(rid)}: {exc}")
