"""Readers of model predictions: Scene-Graph-Benchmark's custom output, our own prediction JSON
and COCO detection results. Pure functions from bytes to :class:`RawImage` records, no Qt.

Each reader checks what it reads (lengths agree, indices in range, numbers finite) and turns a
problem into one AnnotationFileError line naming the file, so a truncated or foreign file is
refused instead of half-loaded. Names stay as the file spells them; mapping them onto the
folder's label set is ``predictions.py``'s job.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from itertools import chain
from typing import Any

import numpy as np

from ..errors import AnnotationFileError
from ..limits import MAX_VG_FILE_BYTES
from .common import load_json_bytes, read_file_bytes, short
from .sgb_scan import sgb_spans

_orjson: Any
try:  # the optional [fast] extra: several times faster on a 100 MB prediction file
    import orjson as _orjson
except ImportError:  # pragma: no cover - exercised where orjson is not installed
    _orjson = None

OUR_FORMAT = "labelimg-rel-predictions"
SGB_INFO_FILE = "custom_data_info.json"
SGB_CHUNK = 100  # images of SGB's output parsed at once (read_sgb_chunked)


@dataclass
class RawImage:
    """One image's predictions as read: boxes xyxy in ``space`` ("frame" pixels or SGB's
    "resized" input), labels/predicates as indices into the file's name lists."""

    file: str
    boxes: np.ndarray  # (N, 4) float64
    box_labels: np.ndarray  # (N,) int64 into RawFile.classes
    box_scores: np.ndarray  # (N,) float64
    rel_pairs: np.ndarray  # (R, 2) int64 box indices
    rel_labels: np.ndarray  # (R,) int64 into RawFile.predicates
    rel_scores: np.ndarray  # (R,) float64
    rel_all: np.ndarray | None  # (R, P) per-predicate scores (NaN: not given), or None


@dataclass
class LazyImage:
    """An image not converted yet: ``load()`` converts and checks it (AnnotationFileError)."""

    file: str
    load: Callable[[], RawImage]


@dataclass
class RawFile:
    fmt: str  # "sgb", "ours", "coco"
    space: str  # "resized" (SGB) or "frame"
    classes: list[str]
    predicates: list[str]
    images: Sequence[RawImage | LazyImage]


def parse_json(path: str) -> Any:
    """A prediction file is a whole dataset's output (SGB's for 10,000 frames is 71 MB): the
    limit is the one for Visual Genome files, not the per-image annotation limit."""
    return parse_json_bytes(read_file_bytes(path, MAX_VG_FILE_BYTES), path)


def parse_json_bytes(data: bytes, path: str) -> Any:
    if _orjson is not None:
        try:
            return _orjson.loads(data[3:] if data.startswith(b"\xef\xbb\xbf") else data)
        except _orjson.JSONDecodeError:
            pass  # the standard library's message names the line
    return load_json_bytes(data, path)


def detect(doc: Any) -> str | None:
    """Which reader a parsed file needs, from its shape; None for none of ours."""
    if isinstance(doc, dict):
        if doc.get("format") == OUR_FORMAT:
            return "ours"
        first = next(iter(doc.values()), None) if doc else None
        if isinstance(first, dict) and "rel_pairs" in first and "bbox" in first:
            return "sgb"
        if doc and all(isinstance(v, dict) for v in doc.values()) and \
                all(k.isdigit() for k in doc):
            return "sgb"
        if "images" in doc and "annotations" in doc:
            return "coco-ground-truth"
    if isinstance(doc, list) and (not doc or isinstance(doc[0], dict)
                                  and {"image_id", "category_id", "bbox"} <= doc[0].keys()):
        return "coco"
    return None


# ---- checks ---------------------------------------------------------------------------------
def _array(raw: Any, path: str, what: str, shape: tuple[int, ...], dtype: type) -> np.ndarray:
    """``raw`` as a checked array; ``shape`` uses -1 for any length (an empty list is fine)."""
    if not isinstance(raw, list):
        raise AnnotationFileError(path, f"{what}: expected a list, got {short(raw)}")
    try:
        arr = np.asarray(raw, dtype=np.float64)
    except (TypeError, ValueError):
        raise AnnotationFileError(path, f"{what}: not a list of numbers") from None
    if arr.size == 0:
        arr = arr.reshape((0, *shape[1:]))
    if arr.ndim != len(shape) or \
            any(s not in (-1, d) for s, d in zip(shape, arr.shape, strict=True)):
        raise AnnotationFileError(path, f"{what}: expected shape {shape}, got {arr.shape}")
    if not np.isfinite(arr).all():
        raise AnnotationFileError(path, f"{what}: holds a non-finite number")
    if dtype is int:
        if not (arr == np.round(arr)).all():
            raise AnnotationFileError(path, f"{what}: expected whole numbers")
        return arr.astype(np.int64)
    return arr


def _index(arr: np.ndarray, size: int, path: str, what: str) -> None:
    if arr.size and (arr.min() < 0 or arr.max() >= size):
        raise AnnotationFileError(path, f"{what}: index {int(arr.max())} out of range "
                                        f"(0-{size - 1})")


def _names(raw: Any, path: str, what: str) -> list[str]:
    if not isinstance(raw, list) or not all(isinstance(n, str) for n in raw):
        raise AnnotationFileError(path, f"{what}: expected a list of names")
    return list(raw)


def _field(entry: Any, key: str, path: str, where: str) -> Any:
    if not isinstance(entry, dict) or key not in entry:
        raise AnnotationFileError(path, f"{where}: no '{key}'")
    return entry[key]


# ---- Scene-Graph-Benchmark custom output ----------------------------------------------------
def _sgb_info(path: str, info_path: str | None) -> tuple[list[str], list[str], list[str]]:
    """idx_to_files, ind_to_classes, ind_to_predicates of ``custom_data_info.json``."""
    info_path = info_path or os.path.join(os.path.dirname(os.path.abspath(path)), SGB_INFO_FILE)
    if not os.path.exists(info_path):
        raise AnnotationFileError(path, f"SGB predictions need {SGB_INFO_FILE} beside them "
                                        f"(not found: {info_path})")
    info = parse_json(info_path)
    if not isinstance(info, dict):
        raise AnnotationFileError(info_path, "expected an object with idx_to_files, "
                                             "ind_to_classes, ind_to_predicates")
    files = _names(_field(info, "idx_to_files", info_path, "custom_data_info"), info_path,
                   "idx_to_files")
    classes = _names(_field(info, "ind_to_classes", info_path, "custom_data_info"), info_path,
                     "ind_to_classes")
    predicates = _names(_field(info, "ind_to_predicates", info_path, "custom_data_info"),
                        info_path, "ind_to_predicates")
    if len(classes) < 2 or len(predicates) < 2:
        raise AnnotationFileError(info_path, "ind_to_classes and ind_to_predicates need the "
                                             "background entry and at least one name")
    return files, classes, predicates


def _sgb_key(key: str, files: list[str], path: str) -> str:
    if not key.isdigit() or int(key) >= len(files):
        raise AnnotationFileError(path, f"image {key}: no such index in idx_to_files "
                                        f"({len(files)} files)")
    return files[int(key)]


def _sgb_image(key: str, entry: Any, files: list[str], n_classes: int, n_pred: int,
               path: str) -> RawImage:
    """One image, checked field by field (the careful path: it names what is wrong)."""
    where = f"image {key}"
    file = _sgb_key(key, files, path)
    boxes = _array(_field(entry, "bbox", path, where), path, f"{where} bbox", (-1, 4), float)
    n = len(boxes)
    labels = _array(_field(entry, "bbox_labels", path, where), path,
                    f"{where} bbox_labels", (n,), int)
    _index(labels, n_classes, path, f"{where} bbox_labels")
    if labels.size and labels.min() < 1:
        raise AnnotationFileError(path, f"{where} bbox_labels: 0 is SGB's background")
    scores = _array(_field(entry, "bbox_scores", path, where), path,
                    f"{where} bbox_scores", (n,), float)
    pairs = _array(_field(entry, "rel_pairs", path, where), path, f"{where} rel_pairs",
                   (-1, 2), int)
    _index(pairs, n, path, f"{where} rel_pairs")
    r = len(pairs)
    rel_labels = _array(_field(entry, "rel_labels", path, where), path,
                        f"{where} rel_labels", (r,), int)
    _index(rel_labels, n_pred, path, f"{where} rel_labels")
    rel_scores = _array(_field(entry, "rel_scores", path, where), path,
                        f"{where} rel_scores", (r,), float)
    rel_all = None
    if entry.get("rel_all_scores") is not None:
        rel_all = _array(entry["rel_all_scores"], path, f"{where} rel_all_scores",
                         (r, n_pred), float)[:, 1:]
    if rel_labels.size and rel_labels.min() < 1:
        raise AnnotationFileError(path, f"{where} rel_labels: 0 is SGB's background")
    return RawImage(file, boxes, labels - 1, scores, pairs, rel_labels - 1, rel_scores, rel_all)


def read_sgb(doc: dict[str, Any], path: str, info_path: str | None = None,
             lazy: bool = False) -> RawFile:
    """``custom_prediction.json`` (index -> bbox, bbox_labels, bbox_scores, rel_pairs,
    rel_labels, rel_scores, rel_all_scores) with ``custom_data_info.json`` (idx_to_files,
    ind_to_classes, ind_to_predicates; found beside it unless given). Index 0 of both name
    lists is SGB's background; rel_all_scores keep their background column until here.

    ``lazy``: only the file names are checked now; each image is converted (and checked) when
    first asked for, so the window shows the open frame's predictions without converting
    millions of numbers first."""
    files, classes, predicates = _sgb_info(path, info_path)
    n_classes, n_pred = len(classes), len(predicates)
    images: Sequence[RawImage | LazyImage]
    if lazy:
        images = [LazyImage(_sgb_key(key, files, path),
                            partial(_sgb_image, key, entry, files, n_classes, n_pred, path))
                  for key, entry in doc.items()]
        return RawFile("sgb", "resized", classes[1:], predicates[1:], images)
    fast = _sgb_fast(doc, files, n_classes, n_pred)
    images = list(fast) if fast is not None else [  # else the careful path names the problem
        _sgb_image(key, entry, files, n_classes, n_pred, path) for key, entry in doc.items()]
    return RawFile("sgb", "resized", classes[1:], predicates[1:], images)


def _sgb_span(key: str, data: bytes, span: tuple[int, int], files: list[str], n_classes: int,
              n_pred: int, path: str) -> RawImage:
    """One image parsed from its bytes (``sgb_scan``), then checked as the careful path does."""
    try:
        entry = parse_json_bytes(data[span[0]:span[1]], path)
    except AnnotationFileError as exc:
        raise AnnotationFileError(path, f"image {key} (bytes {span[0]}-{span[1]}): "
                                        f"{exc.reason}") from None
    return _sgb_image(key, entry, files, n_classes, n_pred, path)


def read_sgb_spans(data: bytes, spans: dict[str, tuple[int, int]], path: str,
                   info_path: str | None = None) -> RawFile:
    """SGB's output read lazily from its bytes: each image is parsed, converted and checked
    when first asked for; nothing but the layout and the indices is looked at now."""
    files, classes, predicates = _sgb_info(path, info_path)
    images: list[RawImage | LazyImage] = [
        LazyImage(_sgb_key(key, files, path),
                  partial(_sgb_span, key, data, span, files, len(classes), len(predicates), path))
        for key, span in spans.items()]
    return RawFile("sgb", "resized", classes[1:], predicates[1:], images)


def read_sgb_chunked(data: bytes, spans: dict[str, tuple[int, int]], path: str,
                     info_path: str | None = None) -> RawFile | None:
    """SGB's output in its layout (``sgb_scan``), parsed and converted SGB_CHUNK entries at a
    time: the same images as ``read_sgb`` of the whole file, but a parsed chunk's objects
    are freed before the next is parsed, so their memory is reused instead of a gigabyte of
    fresh pages (a third of the CPU of the whole-file parse was the kernel providing them).
    None when any chunk is not plainly valid: the whole file is then read the careful way,
    which names the problem."""
    files, classes, predicates = _sgb_info(path, info_path)
    keys = list(spans)
    images: list[RawImage | LazyImage] = []
    for start in range(0, len(keys), SGB_CHUNK):
        part = keys[start:start + SGB_CHUNK]
        text = b"{" + b",".join(b'"%s":%s' % (key.encode("ascii"), data[slice(*spans[key])])
                                for key in part) + b"}"
        try:
            doc = parse_json_bytes(text, path)
        except AnnotationFileError:
            return None
        fast = _sgb_fast(doc, files, len(classes), len(predicates)) \
            if isinstance(doc, dict) and len(doc) == len(part) else None
        if fast is None:
            return None
        images += fast
        del doc  # freed before the next chunk is parsed: its memory is reused
    return RawFile("sgb", "resized", classes[1:], predicates[1:], images)


def _flat(entries: list[Any], key: str, width: int = 0) -> np.ndarray:
    """Field ``key`` of every entry as one flat array (rows of ``width`` numbers when given):
    numpy reads the numbers straight off a chained iterator, about twice as fast as from
    nested lists. Raises TypeError/ValueError on anything but numbers in that shape."""
    rows = chain.from_iterable(e[key] for e in entries)
    if not width:
        return np.fromiter(rows, dtype=np.float64)
    listed = list(rows)
    if listed and set(map(len, listed)) != {width}:
        raise ValueError(f"{key}: rows of another length")
    return np.fromiter(chain.from_iterable(listed), dtype=np.float64).reshape(-1, width)


def _sgb_fast(doc: dict[str, Any], files: list[str], n_classes: int, n_pred: int
              ) -> list[RawImage] | None:
    """All images at once (one numpy conversion per field, not per image): ~40x faster on a
    10,000-image file. None when anything is off; the careful reader then names it."""
    try:
        keys = list(doc)
        if not all(k.isdigit() and int(k) < len(files) for k in keys):
            return None
        entries = [doc[k] for k in keys]
        nb = np.array([len(e["bbox"]) for e in entries], dtype=np.int64)
        nr = np.array([len(e["rel_pairs"]) for e in entries], dtype=np.int64)
        for key, n in (("bbox_labels", nb), ("bbox_scores", nb), ("rel_labels", nr),
                       ("rel_scores", nr), ("rel_all_scores", nr)):
            if (np.array([len(e[key]) for e in entries], dtype=np.int64) != n).any():
                return None
        boxes = _flat(entries, "bbox", 4)
        labels, scores = _flat(entries, "bbox_labels"), _flat(entries, "bbox_scores")
        pairs = _flat(entries, "rel_pairs", 2)
        rel_labels, rel_scores = _flat(entries, "rel_labels"), _flat(entries, "rel_scores")
        rel_all = _flat(entries, "rel_all_scores", n_pred)
    except (KeyError, TypeError, ValueError, AttributeError):
        return None
    if len(boxes) != nb.sum() or len(pairs) != nr.sum() or len(rel_all) != nr.sum():
        return None
    numbers = (boxes, labels, scores, pairs, rel_labels, rel_scores, rel_all)
    if not all(np.isfinite(a).all() for a in numbers):
        return None
    ints = (labels, pairs, rel_labels)
    if not all((a == np.round(a)).all() for a in ints):
        return None
    if len(labels) and (labels.min() < 1 or labels.max() >= n_classes):
        return None
    if len(rel_labels) and (rel_labels.min() < 1 or rel_labels.max() >= n_pred):
        return None
    if len(pairs) and (pairs.min() < 0 or (pairs >= np.repeat(nb, nr)[:, None]).any()):
        return None
    labels_i, pairs_i, rel_i = (a.astype(np.int64) for a in ints)
    bo, ro = np.concatenate([[0], np.cumsum(nb)]), np.concatenate([[0], np.cumsum(nr)])
    out = []
    for i, key in enumerate(keys):
        b0, b1, r0, r1 = bo[i], bo[i + 1], ro[i], ro[i + 1]
        out.append(RawImage(files[int(key)], boxes[b0:b1], labels_i[b0:b1] - 1, scores[b0:b1],
                            pairs_i[r0:r1], rel_i[r0:r1] - 1, rel_scores[r0:r1],
                            rel_all[r0:r1, 1:]))
    return out


# ---- our own prediction JSON ----------------------------------------------------------------
class _Vocab:
    def __init__(self, names: list[str] | None = None) -> None:
        self.names: list[str] = list(names or [])
        self.index = {n: i for i, n in enumerate(self.names)}

    def id(self, name: Any, path: str, what: str) -> int:
        if not isinstance(name, str) or not name.strip():
            raise AnnotationFileError(path, f"{what}: expected a name, got {short(name)}")
        found = self.index.get(name)
        if found is None:
            found = self.index[name] = len(self.names)
            self.names.append(name)
        return found


def _score(raw: Any, path: str, what: str) -> float:
    if isinstance(raw, bool) or not isinstance(raw, (int, float)) or not math.isfinite(raw):
        raise AnnotationFileError(path, f"{what}: expected a finite score, got {short(raw)}")
    return float(raw)


def read_ours(doc: dict[str, Any], path: str) -> RawFile:
    """``{"format": "labelimg-rel-predictions", "version": 1, "predicates": [...optional order of
    score vectors], "images": [{"file", "boxes": [{"label", "box": [x1, y1, x2, y2], "score"}],
    "relations": [{"subject", "object", "predicate", "score", "scores": [...]}]}]}``; a
    relation may also be the list ``[subject, object, predicate, score]``. Boxes in frame px."""
    if doc.get("version", 1) != 1:
        raise AnnotationFileError(path, f"version {short(doc.get('version'))} is not one this "
                                        "tool reads (1)")
    order = doc.get("predicates")
    classes, predicates = _Vocab(), _Vocab(_names(order, path, "predicates") if order else None)
    n_vector = len(predicates.names) if order else 0
    entries = doc.get("images")
    if not isinstance(entries, list):
        raise AnnotationFileError(path, "'images': expected a list of images")
    images = []
    for i, entry in enumerate(entries):
        where = f"images[{i}]"
        name = _field(entry, "file", path, where)
        if not isinstance(name, str) or not name:
            raise AnnotationFileError(path, f"{where}: 'file' must name the image")
        raw_boxes = entry.get("boxes") or []
        raw_rels = entry.get("relations") or []
        if not isinstance(raw_boxes, list) or not isinstance(raw_rels, list):
            raise AnnotationFileError(path, f"{where}: 'boxes' and 'relations' must be lists")
        coords, labels, scores = [], [], []
        for j, b in enumerate(raw_boxes):
            bw = f"{where} box {j}"
            coords.append(_field(b, "box", path, bw))
            labels.append(classes.id(_field(b, "label", path, bw), path, f"{bw} label"))
            scores.append(_score(b.get("score", 1.0), path, f"{bw} score"))
        boxes = _array(coords, path, f"{where} boxes", (-1, 4), float)
        pairs, rel_labels, rel_scores, vectors = [], [], [], []
        for j, r in enumerate(raw_rels):
            rw = f"{where} relation {j}"
            if isinstance(r, list):
                if len(r) != 4:
                    raise AnnotationFileError(path, f"{rw}: expected [subject, object, "
                                                    "predicate, score]")
                s, o, pred, sc, vec = r[0], r[1], r[2], r[3], None
            else:
                s, o = _field(r, "subject", path, rw), _field(r, "object", path, rw)
                pred, sc, vec = r.get("predicate"), r.get("score"), r.get("scores")
            if vec is not None:
                if not n_vector:
                    raise AnnotationFileError(path, f"{rw}: 'scores' needs the file's "
                                                    "'predicates' list (their order)")
                v = _array(vec, path, f"{rw} scores", (n_vector,), float)
                if pred is None:
                    pred = predicates.names[int(np.argmax(v))]
                if sc is None:
                    sc = float(v[predicates.index[pred]]) if pred in predicates.index else None
            else:
                v = None
            vectors.append(v)
            pairs.append([s, o])
            rel_labels.append(predicates.id(pred, path, f"{rw} predicate"))
            rel_scores.append(_score(sc, path, f"{rw} score"))
        pair_arr = _array(pairs, path, f"{where} relation ends", (-1, 2), int)
        _index(pair_arr, len(boxes), path, f"{where} relation ends")
        all_scores = None
        if any(v is not None for v in vectors):  # a row without: only its own predicate
            all_scores = np.full((len(pairs), len(predicates.names)), np.nan)
            for row, v in enumerate(vectors):
                if v is not None:
                    all_scores[row, :n_vector] = v
                else:
                    all_scores[row, rel_labels[row]] = rel_scores[row]
        images.append(RawImage(name, boxes, np.asarray(labels, dtype=np.int64),
                               np.asarray(scores, dtype=np.float64), pair_arr,
                               np.asarray(rel_labels, dtype=np.int64),
                               np.asarray(rel_scores, dtype=np.float64), all_scores))
    width = len(predicates.names)
    for im in images:  # predicates first met after an image's vectors: NaN (not given)
        if im.rel_all is not None and im.rel_all.shape[1] < width:
            pad = np.full((len(im.rel_all), width - im.rel_all.shape[1]), np.nan)
            im.rel_all = np.hstack([im.rel_all, pad])
    return RawFile("ours", "frame", classes.names, predicates.names, images)


# ---- COCO detection results -----------------------------------------------------------------
def _coco_id(raw: Any, path: str, what: str) -> int | str:
    if isinstance(raw, bool) or not isinstance(raw, (int, str)):
        raise AnnotationFileError(path, f"{what}: expected a number or a name, got {short(raw)}")
    return raw


def read_coco(results: list[Any], path: str, coco_path: str | None) -> RawFile:
    """``[{image_id, category_id, bbox: [x, y, w, h], score}]`` (frame pixels) with the COCO file
    whose ``images`` (id, file_name) and ``categories`` (id, name) they refer to. Box only."""
    if coco_path is None:
        raise AnnotationFileError(path, "COCO detection results need the COCO file that names "
                                        "their images and categories (--coco FILE)")
    coco = parse_json(coco_path)
    if not isinstance(coco, dict) or not isinstance(coco.get("images"), list) or \
            not isinstance(coco.get("categories"), list):
        raise AnnotationFileError(coco_path, "expected a COCO file with 'images' and "
                                             "'categories'")
    files, cats = {}, {}
    for im in coco["images"]:
        name = _field(im, "file_name", coco_path, "image")
        if not isinstance(name, str):
            raise AnnotationFileError(coco_path, f"image file_name: expected a name, got "
                                                 f"{short(name)}")
        files[_coco_id(_field(im, "id", coco_path, "image"), coco_path, "image id")] = name
    for c in coco["categories"]:
        cats[_coco_id(_field(c, "id", coco_path, "category"), coco_path, "category id")] = \
            _field(c, "name", coco_path, "category")
    classes = _Vocab()
    per_image: dict[Any, tuple[list, list, list]] = {}
    for i, det in enumerate(results):
        where = f"result {i}"
        image_id = _coco_id(_field(det, "image_id", path, where), path, f"{where} image_id")
        cat = _coco_id(_field(det, "category_id", path, where), path, f"{where} category_id")
        if image_id not in files:
            raise AnnotationFileError(path, f"{where}: image_id {short(image_id)} is not in "
                                            f"{coco_path}")
        if cat not in cats:
            raise AnnotationFileError(path, f"{where}: category_id {short(cat)} is not in "
                                            f"{coco_path}")
        box = _array(_field(det, "bbox", path, where), path, f"{where} bbox", (4,), float)
        coords, labels, scores = per_image.setdefault(image_id, ([], [], []))
        coords.append([box[0], box[1], box[0] + box[2], box[1] + box[3]])
        labels.append(classes.id(cats[cat], path, f"{where} category"))
        scores.append(_score(det.get("score", 1.0), path, f"{where} score"))
    empty_pairs = np.zeros((0, 2), dtype=np.int64)
    images = [RawImage(str(files[image_id]), np.asarray(c, dtype=np.float64),
                       np.asarray(lbl, dtype=np.int64), np.asarray(s, dtype=np.float64),
                       empty_pairs, np.zeros(0, dtype=np.int64), np.zeros(0), None)
              for image_id, (c, lbl, s) in per_image.items()]
    return RawFile("coco", "frame", classes.names, [], images)


def read_prediction_file(path: str, companion: str | None = None, lazy: bool = False
                         ) -> RawFile:
    """Any of the three formats, told apart by their content; ``companion`` is SGB's
    custom_data_info.json (default: beside the file) or the COCO file of COCO results.
    ``lazy``: SGB's images are parsed and converted when first asked for (the window's way:
    ``read_sgb_spans``, or ``read_sgb`` when the file is laid out otherwise)."""
    data = read_file_bytes(path, MAX_VG_FILE_BYTES)
    spans = sgb_spans(data)
    if spans and lazy:
        return read_sgb_spans(data, spans, path, companion)
    if spans:
        raw = read_sgb_chunked(data, spans, path, companion)
        if raw is not None:
            return raw
    doc = parse_json_bytes(data, path)
    kind = detect(doc)
    if kind == "ours":
        return read_ours(doc, path)
    if kind == "sgb":
        return read_sgb(doc, path, companion, lazy)
    if kind == "coco":
        return read_coco(doc, path, companion)
    if kind == "coco-ground-truth":
        raise AnnotationFileError(path, "this is a COCO ground-truth file; give the detection "
                                        "results (a list of detections) with --coco THIS_FILE")
    raise AnnotationFileError(path, "not a prediction file this tool reads (SGB "
                                    "custom_prediction.json, labelimg-rel-predictions JSON, or "
                                    "COCO detection results)")
