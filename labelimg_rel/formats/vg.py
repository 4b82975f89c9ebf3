"""Visual Genome JSON: build the export files from annotations, and read VG folders back.

Conventions (from the VG data, its python driver and Scene-Graph-Benchmark's loader): object and
relationship ids are unique across the whole export; every file lists the images in the same
order; objects carry exactly ``object_id, x, y, w, h, names, synsets`` (the driver rejects extra
keys); relationship ends use the v1.2 ``name`` spelling.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from ..errors import AnnotationFileError, ModelError
from ..model import Box, ImageAnnotation, RobotPosition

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


def _load_json(folder: str, name: str) -> Any:
    path = os.path.join(folder, name)
    try:
        with open(path, encoding="utf-8") as fh:
            return json.load(fh)
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise AnnotationFileError(path, f"not valid JSON: {exc}") from exc


def _obj_id(obj: dict[str, Any]) -> Any:
    return obj.get("object_id", obj.get("id"))


def _obj_name(obj: dict[str, Any]) -> str:
    names = obj.get("names")
    if isinstance(names, list) and names:
        return str(names[0])
    return str(obj.get("name", "")).strip()


def read_vg(folder: str) -> tuple[list[ImageAnnotation], ImportReport]:
    """Per-image annotations from a VG folder: scene_graphs.json, or objects + relationships."""
    meta = {d["image_id"]: d for d in _load_json(folder, "image_data.json")
            if isinstance(d, dict) and "image_id" in d} \
        if os.path.exists(os.path.join(folder, "image_data.json")) else {}
    if os.path.exists(os.path.join(folder, "scene_graphs.json")):
        graphs = _load_json(folder, "scene_graphs.json")
        entries = [(g.get("image_id"), g.get("objects", []), g.get("relationships", []))
                   for g in graphs]
    elif os.path.exists(os.path.join(folder, "objects.json")):
        objects = {o.get("image_id"): o.get("objects", []) for o in
                   _load_json(folder, "objects.json")}
        rels = {r.get("image_id"): r.get("relationships", []) for r in
                _load_json(folder, "relationships.json")} \
            if os.path.exists(os.path.join(folder, "relationships.json")) else {}
        entries = [(iid, objs, rels.get(iid, [])) for iid, objs in objects.items()]
    else:
        raise AnnotationFileError(folder, "no scene_graphs.json or objects.json here")
    report = ImportReport()
    anns = []
    for image_id, objs, rels in entries:
        ann = _read_image(image_id, meta.get(image_id, {}), objs, rels, report)
        if ann is not None:
            anns.append(ann)
    return anns, report


def _read_image(image_id: Any, info: dict[str, Any], objs: list[Any], rels: list[Any],
                report: ImportReport) -> ImageAnnotation | None:
    width, height = info.get("width"), info.get("height")
    name = info.get("file_name") or os.path.basename(str(info.get("url", ""))) or f"{image_id}.jpg"
    if not isinstance(width, int) or not isinstance(height, int) or width <= 0 or height <= 0:
        report.skipped_images.append(f"image {image_id} ({name}): no width/height in "
                                     "image_data.json")
        return None
    ann = ImageAnnotation(filename=name, width=width, height=height)
    rp = info.get("robot_position")
    if isinstance(rp, dict) and all(isinstance(rp.get(k), (int, float)) for k in "xyz"):
        ann.robot_position = RobotPosition(rp["x"], rp["y"], rp["z"], stamp_ns=rp.get("stamp_ns"))
    local: dict[Any, int] = {}
    for obj in objs:
        try:
            box = ann.add_box(_obj_name(obj) or "object",
                              (obj["x"], obj["y"], obj["x"] + obj["w"], obj["y"] + obj["h"]))
        except (KeyError, TypeError, ModelError) as exc:
            report.skipped_images.append(f"image {image_id} ({name}): bad object "
                                         f"{_obj_id(obj)}: {exc}")
            return None
        local[_obj_id(obj)] = box.id
    for rel in rels:
        subj = rel.get("subject_id", _obj_id(rel.get("subject", {}) or {}))
        obj = rel.get("object_id", _obj_id(rel.get("object", {}) or {}))
        rid = rel.get("relationship_id", rel.get("id"))
        if subj not in local or obj not in local:
            missing = [str(x) for x in (subj, obj) if x not in local]
            report.dangling.append(f"image {image_id} ({name}) relationship {rid}: object id "
                                   f"{', '.join(missing)} not in the image")
            continue
        try:
            ann.add_relation(local[subj], str(rel.get("predicate", "")).strip(), local[obj])
        except ModelError as exc:
            report.dangling.append(f"image {image_id} ({name}) relationship {rid}: {exc}")
    report.images += 1
    report.boxes += len(ann.boxes)
    report.relations += len(ann.relations)
    return ann
