"""Visual Genome JSON: build the export files from annotations, and read VG folders back.

Conventions (from the VG data, its python driver and Scene-Graph-Benchmark's loader): object and
relationship ids are unique across the whole export; every file lists the images in the same
order; objects carry exactly ``object_id, x, y, w, h, names, synsets`` (the driver rejects extra
keys); relationship ends use the v1.2 ``name`` spelling.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from operator import itemgetter
from typing import Any, NamedTuple

from ..errors import AnnotationFileError, ModelError, not_a_folder
from ..limits import MAX_VG_FILE_BYTES
from ..model import ImageAnnotation, RobotPosition
from .common import MAX_SIDE, bad_text, coordinate, load_json_bytes, read_file_bytes, short
from .fast_json import float_json, json_text

VG_FILES = ("image_data.json", "objects.json", "relationships.json", "scene_graphs.json",
            "synsets.json")


Layout = tuple[Callable[[tuple[str, ...]], tuple[str, ...]], ...]


class VGRecord(NamedTuple):
    """One image's VG content, each object and predicate encoded once, in the worker process
    that read the file. Its JSON in objects.json, relationships.json and scene_graphs.json is
    ``"".join(layout[i](args))``, where ``args`` is (image id, object ids..., relationship
    ids...) as text + ``texts``: ``build_vg`` supplies the ids once the global ids are known,
    so the main process only joins ready pieces (no formatting or scanning of text)."""

    width: int
    height: int
    verified: bool
    robot: tuple[float, float, float, int | None] | None
    labels: list[str]
    boxes: list[tuple[int, int, int, int]]  # x, y, w, h
    predicates: list[str]
    pairs: list[tuple[int, int]]  # subject, object as indices into boxes
    texts: tuple[str, ...]
    layout: Layout  # shared by every image with the same boxes count and pairs


# The pieces every image's JSON shares, first in every record's texts (in this order).
_PIECES = ('{"image_id":', ',"objects":[{"object_id":', ',"objects":[]}',
           ',"objects":[],"relationships":[]}', ',"relationships":[{"relationship_id":',
           ',"relationships":[]}', ',"object_id":', '},{"relationship_id":', "}]}")
_IMG, _OBJS, _NO_OBJS, _NO_GRAPH, _RELS, _NO_RELS, _OBJ_ID, _NEXT_REL, _LAST_REL = range(9)
_ENCODED: dict[str, str] = {}  # label or predicate -> JSON string
_PREDICATE: dict[str, tuple[str, str]] = {}  # predicate -> its texts in the two files
_LAYOUTS: dict[tuple[int, tuple[tuple[int, int], ...]], Layout] = {}
_CACHED = 100_000  # entries per cache at most: a hostile dataset cannot grow them forever
_LAYOUTS_CACHED = 4096  # a layout holds a few hundred ints


def _enc(text: str) -> str:
    out = _ENCODED.get(text)
    if out is None:
        out = json_text(text)
        if len(_ENCODED) < _CACHED:
            _ENCODED[text] = out
    return out


def _predicate(predicate: str) -> tuple[str, str]:
    """The text between a relationship's id and its subject's id, in relationships.json and
    in scene_graphs.json: the same for every relationship with this predicate."""
    out = _PREDICATE.get(predicate)
    if out is None:
        head = f',"predicate":{_enc(predicate)},"synsets":[]'
        out = f'{head},"subject":{{"object_id":', f'{head},"subject_id":'
        if len(_PREDICATE) < _CACHED:
            _PREDICATE[predicate] = out
    return out


def vg_record(ann: ImageAnnotation, triples: Iterable[tuple[int, str, int]]) -> VGRecord:
    """The record of an annotation whose relations are ``triples`` (box ids, file order)."""
    boxes = list(ann.boxes.values())
    local = {box.id: i for i, box in enumerate(boxes)}
    rp = ann.robot_position
    return make_record(ann.width, ann.height, ann.verified,
                       None if rp is None else (rp.x, rp.y, rp.z, rp.stamp_ns),
                       [b.label for b in boxes],
                       [(b.xmin, b.ymin, b.xmax - b.xmin, b.ymax - b.ymin) for b in boxes],
                       [(local[s], p, local[o]) for s, p, o in triples])


def make_record(width: int, height: int, verified: bool,
                robot: tuple[float, float, float, int | None] | None, labels: list[str],
                geometry: list[tuple[int, int, int, int]], rels: list[tuple[int, str, int]]
                ) -> VGRecord:
    """The record from boxes (label, x y w h) and relations (subject index, predicate, object
    index): the one encoder of both readings, so they give the same bytes."""
    n, m = len(labels), len(rels)
    entries, subjects, objects = [], [], []
    for label, (x, y, w, h) in zip(labels, geometry, strict=True):
        geo = f',"x":{x},"y":{y},"w":{w},"h":{h}'
        name = _enc(label)
        entries.append(f'{geo},"names":[{name}],"synsets":[]}},{{"object_id":')
        end = f'{geo},"name":{name},"synsets":[]}}'
        subjects.append(f'{end},"object":{{"object_id":')
        objects.append(f'{end}}},{{"relationship_id":')
    last_graph = last_object = ""
    if n:
        last = entries[-1][:-len(',{"object_id":')]
        entries[-1] = f"{last}]}}"
        last_graph = f'{last}],"relationships":[' + ('{"relationship_id":' if m else "]}")
    if m:
        last_object = objects[rels[-1][2]][:-len(',{"relationship_id":')] + "]}"
    heads: list[str] = []
    for _, predicate, _ in rels:
        heads += _PREDICATE.get(predicate) or _predicate(predicate)
    pairs = [(s, o) for s, _, o in rels]
    key = (n, tuple(pairs))
    return VGRecord(width, height, verified, robot, labels, geometry, [r[1] for r in rels],
                    pairs,
                    (*_PIECES, *entries, *subjects, *objects, last_graph, last_object, *heads),
                    _LAYOUTS.get(key) or _layout(key))


def _layout(key: tuple[int, tuple[tuple[int, int], ...]]) -> Layout:
    """Which args make each file's JSON, for ``n`` boxes related as ``pairs``: args are
    0 the image id, 1.. the object ids, 1+n.. the relationship ids, then from t the texts of
    make_record: _PIECES; per box its text after its id in objects.json, as a subject and as an
    object in relationships.json; the last box's text in scene_graphs.json; the last
    relationship's object text; per relationship its two predicate texts."""
    n, pairs = key
    m = len(pairs)
    t = 1 + n + m
    e, sj, ob = t + 9, t + 9 + n, t + 9 + 2 * n
    obj_slots = [t + _IMG, 0, t + (_OBJS if n else _NO_OBJS)]
    for i in range(n):
        obj_slots += (1 + i, e + i)
    graph_slots = obj_slots.copy()
    graph_slots[-1] = e + 3 * n if n else t + _NO_GRAPH
    rel_slots = [t + _IMG, 0, t + (_RELS if m else _NO_RELS)]
    p = e + 3 * n + 2
    for k, (s, o) in enumerate(pairs):
        rel_slots += (1 + n + k, p + 2 * k, 1 + s, sj + s, 1 + o, ob + o)
        graph_slots += (1 + n + k, p + 2 * k + 1, 1 + s, t + _OBJ_ID, 1 + o, t + _NEXT_REL)
    if m:
        rel_slots[-1] = e + 3 * n + 1
        graph_slots[-1] = t + _LAST_REL
    layout = (itemgetter(*obj_slots), itemgetter(*rel_slots), itemgetter(*graph_slots))
    if len(_LAYOUTS) < _LAYOUTS_CACHED:
        _LAYOUTS[key] = layout
    return layout


@dataclass
class VGExport:
    """The export in memory: image_data entries as dicts (small, read by the SGB writer), the
    three large files as JSON text, and the records for the SGG arrays."""

    image_data: list[dict[str, Any]] = field(default_factory=list)
    records: list[VGRecord] = field(default_factory=list)
    texts: dict[str, str] = field(default_factory=dict)

    def labels(self) -> list[str]:
        return [label for r in self.records for label in r.labels]

    def predicates(self) -> list[str]:
        return [p for r in self.records for p in r.predicates]

    def files(self) -> dict[str, str]:
        """File name -> JSON text, for every VG file."""
        return dict(self.texts)


def _number(value: float) -> str:
    return str(value) if type(value) is int else float_json(value)


def _image_json(entry: dict[str, Any]) -> str:
    """An image_data.json entry, its floats by float_json (the text is the same with or
    without orjson)."""
    rp, px = entry["robot_position"], entry["robot_pixel"]
    robot = "null" if rp is None else (
        f'{{"x":{_number(rp["x"])},"y":{_number(rp["y"])},"z":{_number(rp["z"])},'
        f'"stamp_ns":{"null" if rp["stamp_ns"] is None else int(rp["stamp_ns"])}}}')
    pixel = "null" if px is None else f"[{','.join(map(_number, px))}]"
    return (f'{{"image_id":{entry["image_id"]},"url":{json_text(entry["url"])},'
            f'"width":{entry["width"]},"height":{entry["height"]},"coco_id":null,'
            f'"flickr_id":null,"file_name":{json_text(entry["file_name"])},'
            f'"robot_position":{robot},"robot_pixel":{pixel}}}')


def build_vg(images: Iterable[tuple[int, str, str, VGRecord]],
             project: Callable[[tuple[float, float, float]], list[float] | None] | None = None
             ) -> VGExport:
    """The five VG files from (image id, file name, url, record), ids assigned in image order;
    ``project`` (a camera) gives each robot position's pixel, ``robot_pixel`` [u, v] or null."""
    out = VGExport()
    objects, relationships, graphs = [], [], []
    next_obj = next_rel = 1
    for image_id, file_name, url, rec in images:
        rp = rec.robot
        out.image_data.append({
            "image_id": image_id, "url": url, "width": rec.width, "height": rec.height,
            "coco_id": None, "flickr_id": None, "file_name": file_name,
            "robot_position": None if rp is None else
            {"x": rp[0], "y": rp[1], "z": rp[2], "stamp_ns": rp[3]},
            "robot_pixel": None if rp is None or project is None else project(rp[:3])})
        n, m = len(rec.labels), len(rec.predicates)
        args = (str(image_id), *map(str, range(next_obj, next_obj + n)),
                *map(str, range(next_rel, next_rel + m)), *rec.texts)
        objects_of, relationships_of, graph_of = rec.layout
        objects.append("".join(objects_of(args)))
        relationships.append("".join(relationships_of(args)))
        graphs.append("".join(graph_of(args)))
        next_obj += n
        next_rel += m
        out.records.append(rec)
    out.texts = {"image_data.json": f"[{','.join(map(_image_json, out.image_data))}]",
                 "objects.json": f"[{','.join(objects)}]",
                 "relationships.json": f"[{','.join(relationships)}]",
                 "scene_graphs.json": f"[{','.join(graphs)}]", "synsets.json": "[]"}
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
    doc = load_json_bytes(read_file_bytes(path, MAX_VG_FILE_BYTES), path)
    if not isinstance(doc, kind):
        raise AnnotationFileError(path, f"expected a JSON {kind.__name__}, found "
                                        f"{type(doc).__name__}")
    return doc


def _key(value: Any) -> int | str | None:
    """An image or object id usable as a dict key (VG uses integers; text is tolerated)."""
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        return None
    return value


def _image_key(entry: dict[str, Any]) -> int | str | None:
    """An entry's image id: ``image_id`` (VG 1.2), else ``id`` (VG 1.0/1.4 image_data.json;
    the VG driver accepts both). Whole-number text counts as that number, so ``"7"`` in one
    file finds ``7`` in another."""
    raw = entry.get("image_id")
    key = _key(raw if raw is not None else entry.get("id"))
    if isinstance(key, str) and key.strip().isdigit() and len(key.strip()) < 19:
        return int(key.strip())
    return key


@dataclass
class _Meta:
    """image_data.json by image id, and what made entries of it unusable."""

    present: bool = False
    by_id: dict[Any, dict[str, Any]] = field(default_factory=dict)
    without_id: int = 0
    entries: int = 0

    def info(self, key: Any) -> dict[str, Any]:
        """The image's entry; _Skip with the real reason when there is none."""
        found = self.by_id.get(key)
        if found is not None:
            return found
        if not self.present:
            raise _Skip(f"image {short(key)}: no image_data.json in the folder (it holds the "
                        "image sizes, which the annotation needs)")
        extra = (f"; {self.without_id} of its {self.entries} entries have no usable image_id "
                 "or id" if self.without_id else "")
        raise _Skip(f"image {short(key)}: not listed in image_data.json (its width/height are "
                    f"needed){extra}")


def _load_meta(folder: str) -> _Meta:
    meta = _Meta()
    if not os.path.exists(os.path.join(folder, "image_data.json")):
        return meta
    meta.present = True
    for d in _load_json(folder, "image_data.json"):
        meta.entries += 1
        key = _image_key(d) if isinstance(d, dict) else None
        if key is None:
            meta.without_id += 1
        else:
            meta.by_id.setdefault(key, d)  # a repeated id: the first entry counts
    return meta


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
        return [(_image_key(g), g.get("objects", []), g.get("relationships", []))
                if isinstance(g, dict) else (None, g, None)
                for g in _load_json(folder, "scene_graphs.json")]
    if os.path.exists(os.path.join(folder, "objects.json")):
        objects: dict[Any, Any] = {}
        entries: list[tuple[Any, Any, Any]] = []
        for o in _load_json(folder, "objects.json"):
            iid = _image_key(o) if isinstance(o, dict) else None
            if iid is None:
                entries.append((None, o, None))  # reported as skipped below
            else:
                objects[iid] = o.get("objects", [])
        rels: dict[Any, Any] = {}
        if os.path.exists(os.path.join(folder, "relationships.json")):
            for r in _load_json(folder, "relationships.json"):
                iid = _image_key(r) if isinstance(r, dict) else None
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
        raise AnnotationFileError(folder, not_a_folder(os.fspath(folder)))
    meta = _load_meta(folder)
    report = ImportReport()
    anns: list[ImageAnnotation] = []
    for image_id, objs, rels in _entries(folder):
        key = _key(image_id)
        try:
            if key is None:
                raise _Skip(f"image {short(image_id)}: not an entry with an integer image_id "
                            "(or id)")
            ann = _read_image(key, meta.info(key), objs, rels, report)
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
    width, height = _side(info.get("width")), _side(info.get("height"))
    if width is None or height is None:
        raise _Skip(f"{where}: width/height in image_data.json must be whole numbers from 1 "
                    f"to {MAX_SIDE}, found {short(info.get('width'))} x "
                    f"{short(info.get('height'))}")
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


def _side(raw: Any) -> int | None:
    """A pixel size: an int, or a float with no fraction (some writers emit 640.0)."""
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        return None
    if isinstance(raw, float) and not (raw == raw and raw.is_integer()):
        return None
    return int(raw) if 0 < raw <= MAX_SIDE else None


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
