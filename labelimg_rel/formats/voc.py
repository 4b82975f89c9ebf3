"""Pascal VOC XML with relations: our per-image annotation file.

LabelImg 1.8.6 reads these files unchanged (it looks only at ``object/name``, ``bndbox``,
``difficult`` and the ``verified`` attribute, and ignores the rest). Elements we do not interpret
are kept as serialized XML and written back, so a file from another tool survives a re-save.

Relations are written as ``<relation><subject_id>..<object_id>..``, not the ``<subject>/<object>``
of the first design: VOC scripts that walk ``root.iter('object')`` (darknet's voc_label.py,
torchvision's VOC parser) would take a relation's ``<object>`` for a box and crash. Both
spellings are read.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator

from lxml import etree

from ..atomic import atomic_write_bytes
from ..errors import AnnotationFileError, ModelError
from ..limits import MAX_ANNOTATION_BYTES, size_text
from ..model import Box, ImageAnnotation, RobotPosition, UnresolvedRelation
from .common import (
    MAX_ID,
    MAX_SIDE,
    coordinate,
    finite_number,
    image_side,
    int64,
    parse_id,
    read_file_bytes,
    short,
)
from .voc_template import template_bytes

_KNOWN_TOP = {"folder", "filename", "path", "size", "segmented", "robot_position", "object",
              "relation", "unresolved_relation"}
_COORD_LIMIT = 10 * MAX_SIDE  # coordinate()'s default limit
_KNOWN_OBJECT = {"id", "name", "pose", "truncated", "difficult", "bndbox"}


MAX_XML_TEXT = 10_000_000  # libxml2's limit on one text node without huge_tree (bytes)


def safe_parser(remove_blank_text: bool = False) -> etree.XMLParser:
    """A parser for files from other people: no entity expansion, no DTD loading, no network.
    ``remove_blank_text`` drops whitespace between elements (readers that only read field
    values parse faster so)."""
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=False, remove_comments=False, remove_blank_text=remove_blank_text,
    )


def parse_xml_bytes(data: bytes, path: str, parser: etree.XMLParser | None = None
                    ) -> etree._Element:
    """The root of ``data``; ``parser`` is a reused safe_parser (one per thread)."""
    if not data.strip():
        raise AnnotationFileError(path, "file is empty")
    try:
        tree = etree.fromstring(data, parser or safe_parser()).getroottree()
    except etree.XMLSyntaxError as exc:
        raise AnnotationFileError(path, f"not well-formed XML: {exc}") from exc
    # Entities are never expanded, but a file that declares them is hostile or foreign: refuse
    # it rather than save back a half-understood document.
    dtd = tree.docinfo.internalDTD
    if (dtd is not None and list(dtd.iterentities())) or tree.docinfo.system_url:
        raise AnnotationFileError(path, "XML declares entities or an external DTD; refused")
    return tree.getroot()


def _text(el: etree._Element | None, default: str = "") -> str:
    if el is None or el.text is None:
        return default
    return el.text.strip()


def _kids(el: etree._Element | list[etree._Element]) -> dict[str, etree._Element]:
    """First child per tag, in one pass: much cheaper than a find() per field."""
    out: dict[str, etree._Element] = {}
    for child in el:
        tag = child.tag
        if isinstance(tag, str) and tag not in out:
            out[tag] = child
    return out


def _number(kids: dict[str, etree._Element], tag: str, path: str, what: str) -> float:
    return finite_number(_text(kids.get(tag)), path, f"{what}: <{tag}>")


def _side(kids: dict[str, etree._Element], tag: str, path: str) -> int:
    return image_side(_text(kids.get(tag)), path, f"size: <{tag}>")


def read_size(size_el: etree._Element, path: str) -> tuple[int, int, int]:
    """Width, height and depth of ``<size>``, checked (shared with the VG export's reading)."""
    size = _kids(size_el)
    width, height = _side(size, "width", path), _side(size, "height", path)
    depth_raw = _text(size.get("depth"), "3") or "3"
    # isdigit() is True for '²', which int() refuses; more than 16 channels is no image;
    # int() raises on thousands of digits.
    if not (depth_raw.isascii() and depth_raw.isdigit() and len(depth_raw) < 100
            and int(depth_raw) <= 16):
        raise AnnotationFileError(path, f"size: <depth> {short(depth_raw)} is not a channel "
                                        "count (0 to 16)")
    return width, height, int(depth_raw)


def _flag(el: etree._Element | None) -> bool:
    return _text(el, "0").lower() in ("1", "true", "yes")


Problems = list[tuple[str, str]]  # (kind, message), filled by lenient parsing


def _read_box(obj: etree._Element, path: str, index: int, width: int, height: int,
              problems: Problems | None = None) -> tuple[Box, str]:
    """The box and its raw ``<id>`` text ("" when it has none)."""
    kids = _kids(obj)
    label = _text(kids.get("name"))
    what = f"object {index}"
    if not label:
        raise AnnotationFileError(path, f"{what} has no <name>")
    bnd = kids.get("bndbox")
    if bnd is None:
        raise AnnotationFileError(path, f"{what} ({label!r}) has no <bndbox>")
    coords = {c.tag: c.text for c in reversed(bnd)}
    get = coords.get
    x1 = _coordinate((get("xmin") or "").strip(), path, index, "xmin")
    y1 = _coordinate((get("ymin") or "").strip(), path, index, "ymin")
    x2 = _coordinate((get("xmax") or "").strip(), path, index, "xmax")
    y2 = _coordinate((get("ymax") or "").strip(), path, index, "ymax")
    if x2 <= x1 or y2 <= y1:
        raise AnnotationFileError(path, f"{what} ({label!r}) is inverted or empty: "
                                        f"({x1:g},{y1:g})-({x2:g},{y2:g})")
    if x1 < 0 or y1 < 0 or x2 > width or y2 > height:
        message = (f"{what} ({label!r}) lies outside the {width}x{height} image: "
                   f"({x1:g},{y1:g})-({x2:g},{y2:g})")
        if problems is None:
            raise AnnotationFileError(path, message)
        problems.append(("box_outside", message))
        x1, y1 = max(0.0, x1), max(0.0, y1)
        x2, y2 = min(float(width), x2), min(float(height), y2)
    box = Box(0, label, int(round(x1)), int(round(y1)), int(round(x2)), int(round(y2)),
              difficult=_flag(kids.get("difficult")), truncated=_flag(kids.get("truncated")),
              pose=_text(kids.get("pose"), "Unspecified") or "Unspecified")
    if len(kids) > len(_KNOWN_OBJECT.intersection(kids)) or len(obj) > len(kids):
        box.extra_xml = [_serialize(c) for c in obj if _tag(c) not in _KNOWN_OBJECT]
    return box, _text(kids.get("id"))


def _coordinate(text: str, path: str, index: int, tag: str) -> float:
    """coordinate() of a <bndbox> value, its message built only for a bad value."""
    try:
        value = float(text)
    except ValueError:
        value = math.inf
    if math.isfinite(value) and abs(value) <= _COORD_LIMIT:
        return value
    return coordinate(text, path, f"object {index}: <{tag}>")  # raises with its reason


def _tag(el: etree._Element) -> str:
    return el.tag if isinstance(el.tag, str) else ""


def _serialize(el: etree._Element) -> str:
    return etree.tostring(el, encoding="unicode", with_tail=False)


def _read_robot(el: etree._Element, path: str) -> RobotPosition:
    kids = _kids(el)
    x, y, z = (_number(kids, t, path, "robot_position") for t in ("x", "y", "z"))
    stamp, dt = el.get("stamp_ns"), el.get("dt_ms")
    stamp_ns = int64(stamp) if stamp else None
    if stamp and stamp_ns is None:
        raise AnnotationFileError(path, f"robot_position stamp_ns {short(stamp)} is not an "
                                        "integer in the int64 range")
    return RobotPosition(x, y, z, frame=el.get("frame"), stamp_ns=stamp_ns,
                         dt_ms=finite_number(dt, path, "robot_position dt_ms") if dt else None)


def parse_voc(data: bytes, path: str = "<memory>", problems: Problems | None = None
              ) -> ImageAnnotation:
    """Parse our VOC file. Strict by default; with a ``problems`` list, box and relation faults
    (outside the image, dangling, self, duplicate) are recorded there and the rest still loads,
    which is what the review tools need."""
    ann, relations = _read_head_and_boxes(parse_xml_bytes(data, path), path, problems)
    _add_relations(ann, relations, path, problems)
    return ann


Triple = tuple[int, str, int]  # (subject box id, predicate, object box id)
# (index, subject id, predicate, object id, relation id or None, flag, raw id text)
_RelationFields = tuple[int, int, str, int, int | None, str | None, str]


def parse_voc_light(data: bytes, path: str = "<memory>") -> tuple[ImageAnnotation, list[Triple]]:
    """What strict ``parse_voc`` accepts, without building the relation model: the annotation
    holds header and boxes (its ``relations`` may be empty), the relations come as triples in
    file order. Exports read thousands of files and need no relation index. Every check is
    parse_voc's own: a file with anything unusual in its relations goes through the model, so
    it is refused with parse_voc's reason."""
    ann, relations = _read_head_and_boxes(parse_xml_bytes(data, path), path, None)
    try:
        fields = list(_relation_fields(relations, path))
    except AnnotationFileError:
        fields = None  # the model path raises it again, after the relations before it
    if fields is None or not _plain(ann, fields):
        _add_relations(ann, relations, path, None)
        return ann, [(r.subject_id, r.predicate, r.object_id) for r in ann.relations.values()]
    return ann, [(f[1], f[2], f[3]) for f in fields]


def _plain(ann: ImageAnnotation, fields: list[_RelationFields]) -> bool:
    """True when the model would accept every relation as it stands: both ends exist, no self
    relation, a predicate, no repeat, and no explicit id beside automatic ones or twice."""
    boxes = ann.boxes
    for _index, subj, predicate, obj_id, _rid, _flag, _raw in fields:
        if subj == obj_id or not predicate or subj not in boxes or obj_id not in boxes:
            return False
    ids = [f[4] for f in fields if f[4] is not None]
    if ids and (len(ids) != len(fields) or len(set(ids)) != len(ids)):
        return False
    return len({(f[1], f[2], f[3]) for f in fields}) == len(fields)


def _read_head_and_boxes(root: etree._Element, path: str, problems: Problems | None
                         ) -> tuple[ImageAnnotation, list[etree._Element]]:
    """The annotation with header and boxes (ids assigned), and the relation elements."""
    if root.tag != "annotation":
        raise AnnotationFileError(path, f"root element is <{root.tag}>, expected <annotation>")
    children = list(root)  # one pass: a second would make every element proxy again
    top = _kids(children)
    size_el = top.get("size")
    if size_el is None:
        raise AnnotationFileError(path, "missing <size> (image width and height)")
    width, height, depth = read_size(size_el, path)
    ann = ImageAnnotation(
        filename=_text(top.get("filename")),
        width=width, height=height,
        depth=depth,
        folder=_text(top.get("folder")),
        path=_text(top.get("path")),
        verified=root.get("verified", "no").lower() == "yes",
        segmented=_text(top.get("segmented"), "0") or "0",
    )
    if "robot_position" in top:
        ann.robot_position = _read_robot(top["robot_position"], path)
    boxes: list[tuple[int | None, Box]] = []
    relations: list[etree._Element] = []
    for child in children:
        tag = child.tag
        if tag == "relation":
            relations.append(child)
        elif tag == "object":
            index = len(boxes) + 1
            box, raw_id = _read_box(child, path, index, width, height, problems)
            boxes.append((_fast_id(raw_id, path, "object", index) if raw_id else None, box))
        elif tag == "unresolved_relation":
            k = _kids(child)
            ann.unresolved.append(UnresolvedRelation(
                _text(k.get("subject_label")), _text(k.get("predicate")),
                _text(k.get("object_label")), _text(k.get("reason"))))
        elif isinstance(tag, str) and tag not in _KNOWN_TOP:
            ann.extra_xml.append(_serialize(child))
    _assign_box_ids(ann, boxes, path)
    return ann, relations


def _relation_fields(relations: list[etree._Element], path: str
                     ) -> Iterator[_RelationFields]:
    """Each relation's fields in file order, its ids checked (the model checks the rest)."""
    for index, rel_el in enumerate(relations, 1):
        # Child texts in one pass (reversed, so the first of a repeated tag wins): relations
        # are the bulk of a scene-graph file, so this loop is kept lean.
        k = {c.tag: c.text for c in reversed(rel_el)}
        subj = _fast_id(k.get("subject_id") or k.get("subject") or "", path, "relation", index,
                        " subject")
        obj_id = _fast_id(k.get("object_id") or k.get("object") or "", path, "relation", index,
                          " object")
        raw_id = (k.get("id") or "").strip()
        yield (index, subj, (k.get("predicate") or "").strip(), obj_id,
               _fast_id(raw_id, path, "relation", index) if raw_id else None,
               (k.get("flag") or "").strip() or None, raw_id)


def _fast_id(raw: str, path: str, kind: str, index: int, end: str = "") -> int:
    """parse_id of the ``index``-th object or relation, its message built only for a bad id."""
    try:
        value = int(raw)
    except ValueError:
        value = 0
    if 0 < value <= MAX_ID:
        return value
    return _parse_id(raw, path, f"{kind} {index}{end}")  # raises with parse_id's reason


def _add_relations(ann: ImageAnnotation, relations: list[etree._Element], path: str,
                   problems: Problems | None) -> None:
    for index, subj, predicate, obj_id, rel_id, flag, raw_id in _relation_fields(relations,
                                                                                  path):
        what = f"relation {index}"
        try:
            ann.add_relation(subj, predicate, obj_id, relation_id=rel_id, flag=flag)
        except ModelError as exc:
            if problems is None:
                raise AnnotationFileError(path, f"{what}: {exc}") from None
            if exc.kind == "duplicate":  # the model holds it once: nothing of it is lost
                s, o = ann.boxes[subj], ann.boxes[obj_id]
                problems.append(("duplicate", f"{what} (id {raw_id or '?'}): duplicate relation "
                                 f"<{s.label} #{s.id}, {predicate}, {o.label} #{o.id}> kept "
                                 "once"))
                continue
            problems.append((exc.kind, f"{what} (id {raw_id or '?'}): {exc}"))


_parse_id = parse_id


def _assign_box_ids(ann: ImageAnnotation, boxes: list[tuple[int | None, Box]], path: str) -> None:
    """Keep the file's ids; plain LabelImg files have none and get 1..n in document order."""
    explicit = [bid for bid, _ in boxes if bid is not None]
    if len(explicit) != len(set(explicit)):
        dup = sorted({b for b in explicit if explicit.count(b) > 1})
        raise AnnotationFileError(path, f"duplicate object id(s): {dup}")
    taken = set(explicit)
    counter = 0
    for bid, box in boxes:
        if bid is None:
            counter += 1
            while counter in taken:
                counter += 1
            bid = counter
            taken.add(bid)
        box.id = bid
        ann.boxes[bid] = box


def read_voc(path: str | os.PathLike[str], problems: Problems | None = None) -> ImageAnnotation:
    path = os.fspath(path)
    return parse_voc(read_file_bytes(path), path, problems)


def _sub(parent: etree._Element, tag: str, text: object) -> etree._Element:
    el = etree.SubElement(parent, tag)
    el.text = str(text)
    return el


def _append_raw(parent: etree._Element, xml: str) -> None:
    try:
        parent.append(etree.fromstring(xml, safe_parser()))
    except etree.XMLSyntaxError:
        return  # kept XML was ours to begin with; a broken fragment cannot be re-emitted


def to_voc_bytes(ann: ImageAnnotation) -> bytes:
    """The file's bytes: from the template for a plain annotation, else lxml's builder (the
    template gives the builder's bytes; see voc_template)."""
    data = template_bytes(ann)
    return data if data is not None else built_voc_bytes(ann)


def built_voc_bytes(ann: ImageAnnotation) -> bytes:
    """The file's bytes built with lxml (kept foreign XML re-indented, odd text escaped)."""
    root = etree.Element("annotation")
    if ann.verified:
        root.set("verified", "yes")
    _sub(root, "folder", ann.folder)
    _sub(root, "filename", ann.filename)
    _sub(root, "path", ann.path)
    if not any(x.lstrip().startswith("<source") for x in ann.extra_xml):
        source = etree.SubElement(root, "source")
        _sub(source, "database", "Unknown")
    for xml in ann.extra_xml:
        _append_raw(root, xml)
    size = etree.SubElement(root, "size")
    _sub(size, "width", ann.width)
    _sub(size, "height", ann.height)
    _sub(size, "depth", ann.depth)
    _sub(root, "segmented", ann.segmented)
    if ann.robot_position is not None:
        rp = ann.robot_position
        el = etree.SubElement(root, "robot_position")
        if rp.frame:
            el.set("frame", rp.frame)
        if rp.stamp_ns is not None:
            el.set("stamp_ns", str(rp.stamp_ns))
        if rp.dt_ms is not None:
            el.set("dt_ms", f"{rp.dt_ms:.3f}")
        for tag, value in (("x", rp.x), ("y", rp.y), ("z", rp.z)):
            _sub(el, tag, repr(float(value)))
    for box in ann.boxes.values():
        obj = etree.SubElement(root, "object")
        _sub(obj, "id", box.id)
        _sub(obj, "name", box.label)
        _sub(obj, "pose", box.pose)
        _sub(obj, "truncated", int(box.truncated))
        _sub(obj, "difficult", int(box.difficult))
        bnd = etree.SubElement(obj, "bndbox")
        for tag, value in zip(("xmin", "ymin", "xmax", "ymax"), box.rect, strict=True):
            _sub(bnd, tag, int(value))
        for xml in box.extra_xml:
            _append_raw(obj, xml)
    for rel in ann.relations.values():
        el = etree.SubElement(root, "relation")
        _sub(el, "id", rel.id)
        _sub(el, "subject_id", rel.subject_id)
        _sub(el, "predicate", rel.predicate)
        _sub(el, "object_id", rel.object_id)
        if rel.flag:
            _sub(el, "flag", rel.flag)
    for un in ann.unresolved:
        el = etree.SubElement(root, "unresolved_relation")
        _sub(el, "subject_label", un.subject_label)
        _sub(el, "predicate", un.predicate)
        _sub(el, "object_label", un.object_label)
        _sub(el, "reason", un.reason)
    etree.indent(root, space="\t")
    return etree.tostring(root, encoding="utf-8", xml_declaration=False, pretty_print=True)


def _overlong_text(ann: ImageAnnotation) -> str | None:
    """The first field too long for the reader (libxml2 refuses a text node over 10 MB)."""
    fields: list[tuple[str, str]] = [("the file name", ann.filename), ("the path", ann.path),
                                     ("the folder", ann.folder)]
    fields += [(f"the label of box #{b.id}", b.label) for b in ann.boxes.values()]
    fields += [(f"the predicate of relation #{r.id}", r.predicate)
               for r in ann.relations.values()]
    fields += [("a flag", r.flag) for r in ann.relations.values() if r.flag]
    fields += [("an unresolved relation", f"{u.subject_label}{u.predicate}{u.object_label}")
               for u in ann.unresolved]
    for what, text in fields:
        # 4 bytes a character at most: only a long text needs its exact UTF-8 length
        if len(text) * 4 > MAX_XML_TEXT and len(text.encode("utf-8", "replace")) > MAX_XML_TEXT:
            return (f"{what} is {size_text(len(text.encode('utf-8', 'replace')))}, longer "
                    f"than the {MAX_XML_TEXT // 1_000_000} MB an XML reader accepts")
    return None


def write_voc(ann: ImageAnnotation, path: str | os.PathLike[str]) -> None:
    """Refuses (AnnotationFileError) what the reader would refuse rather than writing it: text
    that XML 1.0 cannot hold, a text over libxml2's limit, a file over the size limit."""
    atomic_write_bytes(path, voc_file_bytes(ann, os.fspath(path)))


def voc_file_bytes(ann: ImageAnnotation, path: str) -> bytes:
    """The file's bytes, or AnnotationFileError (naming ``path``) for what the reader would
    refuse (see write_voc); every writer of VOC files goes through here."""
    why = _overlong_text(ann)
    if why is not None:
        raise AnnotationFileError(path, f"cannot be written: {why}; shorten it")
    try:
        data = to_voc_bytes(ann)
    except ValueError as exc:  # lxml: "All strings must be XML compatible"
        raise AnnotationFileError(path, f"cannot be written: {exc}") from None
    if len(data) > MAX_ANNOTATION_BYTES:
        raise AnnotationFileError(path, f"cannot be written: it would be "
                                        f"{size_text(len(data))}, more than the "
                                        f"{size_text(MAX_ANNOTATION_BYTES)} an annotation file "
                                        "may be")
    return data
