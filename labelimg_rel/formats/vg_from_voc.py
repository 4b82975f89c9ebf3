"""A VOC annotation file's VG record, read straight from its parsed tree.

The export reads thousands of files; building the annotation model for each (boxes, relation
index, foreign elements kept for re-saving) costs more than parsing them. Files in the layout
our writer (or LabelImg) produces are read here with the VOC reader's own checks; any other
file, and any value the reader could refuse, goes through the reader itself.
"""

from __future__ import annotations

import threading
from typing import Any

from ..errors import AnnotationFileError
from .common import MAX_ID
from .vg import VGRecord, make_record, vg_record
from .voc import _read_robot, parse_voc_light, parse_xml_bytes, read_size, safe_parser

# The element layouts that our writer (and LabelImg, without <id>) produces: the only ones
# voc_vg_record reads itself; any other layout goes through the VOC reader.
_OBJECT = ("id", "name", "pose", "truncated", "difficult", "bndbox")
_LABELIMG_OBJECT = _OBJECT[1:]
_BNDBOX = ("xmin", "ymin", "xmax", "ymax")
_RELATION = ("id", "subject_id", "predicate", "object_id")
# Blank text between elements is dropped: nothing read here depends on it (every value is
# stripped or parsed as a number), and the VOC reader parses the file afresh.
_PARSER = threading.local()
# make_record's arguments: width, height, verified, robot, labels, x y w h boxes, relations
Parts = tuple[int, int, bool, tuple[float, float, float, int | None] | None, list[str],
              list[tuple[int, int, int, int]], list[tuple[int, str, int]]]


def voc_vg_record(data: bytes, path: str) -> VGRecord:
    """The VG record of a VOC file, read straight from its tree without building the model.

    Files in the layout our writer produces are read here, with the reader's own size and
    robot checks; the rest of the reader's rules hold because a box, id or relation that is
    not plainly valid (out of range, inverted, outside, duplicate, self, dangling, mixed ids,
    an unusual layout) is not judged here at all: the file goes through ``parse_voc_light``,
    which accepts or refuses it exactly as ``parse_voc`` does."""
    parts = plain_parts(data, path)
    return make_record(*parts) if parts is not None else vg_record(*parse_voc_light(data, path))


def plain_parts(data: bytes, path: str) -> Parts | None:
    """``make_record``'s arguments read straight from the tree of a plain file, None for any
    other (the reader must judge it). Scoring a model uses these as they are (it needs no
    VG text), so both readings share every check."""
    parser = getattr(_PARSER, "parser", None)
    if parser is None:  # lxml parsers are reused for speed, but one thread at a time
        parser = _PARSER.parser = safe_parser(remove_blank_text=True)
    try:
        return _plain_parts(parse_xml_bytes(data, path, parser), path)
    except (AnnotationFileError, ValueError, TypeError, KeyError):
        return None  # not plain: the reader gives the verdict and its reason


def _plain_record(root: Any, path: str) -> VGRecord | None:
    """The record of a parsed plain file, or None (or ValueError, TypeError, KeyError)."""
    parts = _plain_parts(root, path)
    return make_record(*parts) if parts is not None else None


def _plain_parts(root: Any, path: str) -> Parts | None:
    """The parts, or None (or ValueError, TypeError, KeyError) when the file is not plain.
    Every element is touched once: element access is the cost here, not the checks."""
    if root.tag != "annotation":
        return None
    size_el = robot_el = None
    objects, relations = [], []
    for child in root:
        tag = child.tag
        if tag == "relation":
            relations.append(child)
        elif tag == "object":
            objects.append(child)
        elif tag == "size":
            size_el = child if size_el is None else size_el
        elif tag == "robot_position":
            robot_el = child if robot_el is None else robot_el
    if size_el is None:
        return None
    width, height, _ = read_size(size_el, path)
    robot = None
    if robot_el is not None:
        rp = _read_robot(robot_el, path)
        robot = (rp.x, rp.y, rp.z, rp.stamp_ns)
    labels, geometry, id_texts = [], [], []
    for obj in objects:
        kids = tuple(obj)
        if len(kids) == 6:
            id_el, name_el, pose, trunc, diff, bnd = kids
            if (id_el.tag, name_el.tag, pose.tag, trunc.tag, diff.tag, bnd.tag) != _OBJECT:
                return None
            id_texts.append(id_el.text)
        else:
            name_el, pose, trunc, diff, bnd = kids  # LabelImg: no <id>, so ids 1..n
            if (name_el.tag, pose.tag, trunc.tag, diff.tag, bnd.tag) != _LABELIMG_OBJECT:
                return None
        label = (name_el.text or "").strip()
        xmin, ymin, xmax, ymax = bnd
        if not label or (xmin.tag, ymin.tag, xmax.tag, ymax.tag) != _BNDBOX:
            return None
        x1, y1 = float(xmin.text), float(ymin.text)
        x2, y2 = float(xmax.text), float(ymax.text)
        # The reader's bounds (NaN fails every comparison): anything else is its to refuse.
        if not (0 <= x1 < x2 <= width and 0 <= y1 < y2 <= height):
            return None
        xi, yi = int(round(x1)), int(round(y1))
        labels.append(label)
        geometry.append((xi, yi, int(round(x2)) - xi, int(round(y2)) - yi))
    n = len(labels)
    if not id_texts:
        id_texts = [str(i) for i in range(1, n + 1)]
    elif len(id_texts) != n or not _unique_ids(id_texts):
        return None  # ids beside boxes without, or a repeated or out-of-range id
    index = {text: i for i, text in enumerate(id_texts)}  # an end spelled otherwise: KeyError
    rels, rel_ids = [], []
    for rel in relations:
        rid, subj, pred, obj = rel  # ValueError for another number of children
        if (rid.tag, subj.tag, pred.tag, obj.tag) != _RELATION:
            return None
        s, predicate, o = index[subj.text], (pred.text or "").strip(), index[obj.text]
        if s == o or not predicate:
            return None
        rel_ids.append(rid.text)
        rels.append((s, predicate, o))
    if rels and not (_unique_ids(rel_ids) and len(set(rels)) == len(rels)):
        return None
    return (width, height, root.get("verified", "no").lower() == "yes", robot, labels, geometry,
            rels)


def _unique_ids(texts: list[str]) -> bool:
    """Every text an id in 1..MAX_ID (int() as the reader reads it), none twice."""
    ids = list(map(int, texts))
    return 0 < min(ids) and max(ids) <= MAX_ID and len(set(ids)) == len(ids)
