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

import os

from lxml import etree

from ..atomic import atomic_write_bytes
from ..errors import AnnotationFileError, ModelError
from .common import coordinate, finite_number, image_side, int64, parse_id, \
    read_file_bytes, short
from ..model import Box, ImageAnnotation, RobotPosition, UnresolvedRelation

_KNOWN_TOP = {"folder", "filename", "path", "size", "segmented", "robot_position", "object",
              "relation", "unresolved_relation"}
_KNOWN_OBJECT = {"id", "name", "pose", "truncated", "difficult", "bndbox"}


def safe_parser() -> etree.XMLParser:
    """A parser for files from other people: no entity expansion, no DTD loading, no network."""
    return etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
        huge_tree=False, remove_comments=False,
    )


def parse_xml_bytes(data: bytes, path: str) -> etree._Element:
    if not data.strip():
        raise AnnotationFileError(path, "file is empty")
    try:
        tree = etree.fromstring(data, safe_parser()).getroottree()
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


def _kids(el: etree._Element) -> dict[str, etree._Element]:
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


def _flag(el: etree._Element | None) -> bool:
    return _text(el, "0").lower() in ("1", "true", "yes")


Problems = list[tuple[str, str]]  # (kind, message), filled by lenient parsing


def _read_box(obj: etree._Element, path: str, index: int, width: int, height: int,
              problems: Problems | None = None) -> Box:
    what = f"object {index}"
    kids = _kids(obj)
    label = _text(kids.get("name"))
    if not label:
        raise AnnotationFileError(path, f"{what} has no <name>")
    bnd = kids.get("bndbox")
    if bnd is None:
        raise AnnotationFileError(path, f"{what} ({label!r}) has no <bndbox>")
    coords = {c.tag: c.text for c in reversed(bnd)}
    x1, y1, x2, y2 = (coordinate((coords.get(t) or "").strip(), path, f"{what}: <{t}>")
                      for t in ("xmin", "ymin", "xmax", "ymax"))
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
    return box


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
    root = parse_xml_bytes(data, path)
    if root.tag != "annotation":
        raise AnnotationFileError(path, f"root element is <{root.tag}>, expected <annotation>")
    top = _kids(root)
    size_el = top.get("size")
    if size_el is None:
        raise AnnotationFileError(path, "missing <size> (image width and height)")
    size = _kids(size_el)
    width, height = _side(size, "width", path), _side(size, "height", path)
    depth_raw = _text(size.get("depth"), "3") or "3"
    # isdigit() is True for '²', which int() refuses; more than 16 channels is no image.
    if not (depth_raw.isascii() and depth_raw.isdigit() and int(depth_raw) <= 16):
        raise AnnotationFileError(path, f"size: <depth> {short(depth_raw)} is not a channel "
                                        "count (0 to 16)")
    depth = int(depth_raw)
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
    for child in root:
        tag = child.tag
        if tag == "object":
            index = len(boxes) + 1
            box = _read_box(child, path, index, width, height, problems)
            raw_id = _text(child.find("id"))
            boxes.append((_parse_id(raw_id, path, f"object {index}") if raw_id else None, box))
        elif tag == "relation":
            relations.append(child)
        elif tag == "unresolved_relation":
            k = _kids(child)
            ann.unresolved.append(UnresolvedRelation(
                _text(k.get("subject_label")), _text(k.get("predicate")),
                _text(k.get("object_label")), _text(k.get("reason"))))
        elif isinstance(tag, str) and tag not in _KNOWN_TOP:
            ann.extra_xml.append(_serialize(child))
    _assign_box_ids(ann, boxes, path)
    for index, rel_el in enumerate(relations, 1):
        what = f"relation {index}"
        # Child texts in one pass (reversed, so the first of a repeated tag wins): relations
        # are the bulk of a scene-graph file, so this loop is kept lean.
        k = {c.tag: c.text for c in reversed(rel_el)}
        subj = _parse_id(k.get("subject_id") or k.get("subject") or "", path, what + " subject")
        obj_id = _parse_id(k.get("object_id") or k.get("object") or "", path, what + " object")
        raw_id = (k.get("id") or "").strip()
        try:
            ann.add_relation(subj, (k.get("predicate") or "").strip(), obj_id,
                             relation_id=_parse_id(raw_id, path, what) if raw_id else None,
                             flag=(k.get("flag") or "").strip() or None)
        except ModelError as exc:
            if problems is None:
                raise AnnotationFileError(path, f"{what}: {exc}") from None
            problems.append((exc.kind, f"{what} (id {raw_id or '?'}): {exc}"))
    return ann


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


def write_voc(ann: ImageAnnotation, path: str | os.PathLike[str]) -> None:
    """Refuses (AnnotationFileError) text that XML 1.0 cannot hold rather than half-writing."""
    path = os.fspath(path)
    try:
        data = to_voc_bytes(ann)
    except ValueError as exc:  # lxml: "All strings must be XML compatible"
        raise AnnotationFileError(path, f"cannot be written: {exc}") from None
    atomic_write_bytes(path, data)
