"""A seeded corpus of malformed inputs for the fuzz test (tests/e2e/test_fuzz.py).

Every family of the fuzz issue is here: numbers beyond int64/float range, deeply nested and
huge-digit JSON, control characters and lone surrogates, odd digits (``²``), decompression-bomb
image headers, symlink loops and FIFOs, wrong JSON types in every VG file, over-long CSV fields,
32-bit-overflowing ids, crowded frames, plus truncation, wrong roots, garbage, BOMs and NULs.
The same seed always gives the same bytes, so a failure can be replayed.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import random
import stat
import struct
import time
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from PIL import Image

SEED = 20240611
BIG = 10**30  # beyond int64 and far beyond any pixel size
HUGE_DIGITS = "1" + "0" * 5000  # beyond Python's int-from-text digit limit
INT31 = 2**31 - 1
CTRL, SURROGATE = "cup\x01\x07", "cup\ud800"
LONG_FIELD = "7" * (130 * 1024)  # over csv's 128 KiB field limit


def png_bytes(size: tuple[int, int] = (64, 48), colour: tuple[int, int, int] = (90, 120, 150)
              ) -> bytes:
    buf = io.BytesIO()
    Image.new("RGB", size, colour).save(buf, "PNG")
    return buf.getvalue()


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(
        ">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def bomb_png(width: int = 100_000, height: int = 100_000) -> bytes:
    """A PNG whose header claims 10^10 pixels: decoding it would need 30 GB."""
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", ihdr)
            + _chunk(b"IDAT", zlib.compress(b"\x00" * 64)) + _chunk(b"IEND", b""))


def bomb_jpeg() -> bytes:
    """A JPEG header claiming 65500 x 65500 pixels (4.3 G pixels)."""
    sof = struct.pack(">BHHB", 8, 65500, 65500, 1) + b"\x01\x11\x00"
    return (b"\xff\xd8" + b"\xff\xc0" + struct.pack(">H", len(sof) + 2) + sof
            + b"\xff\xda\x00\x08\x01\x01\x00\x00\x3f\x00" + b"\x00" * 32 + b"\xff\xd9")


def voc(boxes: list[tuple] | None = None, rels: list[tuple] | None = None,
        size: tuple[object, object, object] = (64, 48, 3), extra: str = "",
        root: str = "annotation", attrs: str = "") -> str:
    """A VOC + relations file; boxes are (id, name, xmin, ymin, xmax, ymax), relations
    (id, subject, predicate, object); any field may be a malformed string."""
    boxes = [(1, "cup", 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40)] if boxes is None else boxes
    rels = [(1, 1, "left of", 2)] if rels is None else rels
    w, h, d = size
    parts = [f"<{root}{attrs}><filename>x.png</filename>",
             f"<size><width>{w}</width><height>{h}</height><depth>{d}</depth></size>", extra]
    for bid, name, x1, y1, x2, y2 in boxes:
        id_el = "" if bid is None else f"<id>{bid}</id>"
        parts.append(f"<object>{id_el}<name>{name}</name><bndbox><xmin>{x1}</xmin>"
                     f"<ymin>{y1}</ymin><xmax>{x2}</xmax><ymax>{y2}</ymax></bndbox></object>")
    for rid, s, p, o in rels:
        parts.append(f"<relation><id>{rid}</id><subject_id>{s}</subject_id>"
                     f"<predicate>{p}</predicate><object_id>{o}</object_id></relation>")
    parts.append(f"</{root}>")
    return "".join(parts)


def ref_json(annotations: object = None, predicates: object = None, image: object = "x.png"
             ) -> object:
    """One reference-format document (a list with one entry)."""
    if annotations is None:
        annotations = [{"label": "cup", "coordinates": {"x": 12, "y": 12, "width": 10,
                                                        "height": 10}},
                       {"label": "bowl", "coordinates": {"x": 45, "y": 25, "width": 20,
                                                         "height": 20}}]
    if predicates is None:
        predicates = [{"ID": "1", "subject_label": "cup", "object_label": "bowl",
                       "predicate": "left of"}]
    return [{"image": image, "annotations": annotations, "predicates": predicates}]


def crowded_voc(n: int, rid: int | None = None, seed: int = 0) -> str:
    rng = random.Random(seed)
    boxes = []
    for k in range(n):
        x, y = rng.randrange(0, 600), rng.randrange(0, 440)
        w, h = rng.randrange(5, 40), rng.randrange(5, 40)
        boxes.append((k + 1, f"obj{k % 5}", x, y, x + w, y + h))
    rels = [(rid, 1, "left of", 2)] if rid is not None else []
    return voc(boxes, rels, size=(640, 480, 3))


def _truncations(rng: random.Random, text: bytes, n: int) -> list[bytes]:
    return [text[:rng.randrange(1, len(text) - 1)] for _ in range(n)]


def _garbage(rng: random.Random, n: int) -> bytes:
    return bytes(rng.randrange(256) for _ in range(n))


_SPICE = [b"\x00", b"\xff", b"<", b">", b"&", b'"', b"-1", b"1e400", str(BIG).encode(),
          b"\xef\xbb\xbf", b"\xed\xa0\x80", b"\x01", b"\xc2\xb2", b"]", b"}", b"{", b"[", b","]


def mutate(rng: random.Random, data: bytes, n: int) -> list[bytes]:
    """Classic byte-level mutants: flips, deletions, duplicated slices and spliced tokens."""
    out = []
    for _ in range(n):
        buf = bytearray(data)
        for _step in range(rng.randrange(1, 4)):
            i = rng.randrange(len(buf))
            op = rng.randrange(4)
            if op == 0:
                buf[i] = rng.randrange(256)
            elif op == 1:
                del buf[i:i + rng.randrange(1, 12)]
            elif op == 2:
                j = min(len(buf), i + rng.randrange(1, 30))
                buf[i:i] = buf[i:j]
            else:
                buf[i:i] = rng.choice(_SPICE)
        out.append(bytes(buf))
    return out


def voc_family(rng: random.Random) -> dict[str, bytes]:
    """Annotation XML files, by case name."""
    good = voc().encode()
    out: dict[str, bytes] = {"voc_ok": good, "voc_empty": b"", "voc_blank": b"  \n\t ",
                             "voc_bom": b"\xef\xbb\xbf" + good,
                             "voc_nul": good[:40] + b"\x00" + good[40:],
                             "voc_utf16": voc().encode("utf-16"),
                             "voc_garbage": _garbage(rng, 300),
                             "voc_root": voc(root="annotations").encode(),
                             "voc_html": b"<html><body>not a label</body></html>",
                             "voc_json": b'{"annotation": 1}'}
    for k, cut in enumerate(_truncations(rng, good, 4)):
        out[f"voc_trunc{k}"] = cut
    sizes = {"wbig": (BIG, 48, 3), "wabs": (1_000_000, 48, 3), "wneg": (-64, 48, 3),
             "wzero": (0, 48, 3), "wnan": ("nan", 48, 3), "winf": ("inf", 48, 3),
             "w1e400": ("1e400", 48, 3), "wtext": ("wide", 48, 3), "wdigits": (HUGE_DIGITS, 48, 3),
             "hbig": (64, 99_999_999, 3), "dsup": (64, 48, "²"), "dbig": (64, 48, BIG),
             "dneg": (64, 48, -3), "wfloat": ("64.7", "48.2", 3), "wsup": ("6²", 48, 3)}
    for name, size in sizes.items():
        out[f"voc_{name}"] = voc(size=size).encode()
    out["voc_nosize"] = b"<annotation><object><name>a</name></object></annotation>"
    coords = {"xbig": (BIG, 2, BIG + 5, 20), "x1e400": (2, 2, "1e400", 20),
              "xdigits": (2, 2, HUGE_DIGITS, 20), "xnan": ("nan", 2, 20, 20),
              "xneg": (-50, -50, 20, 20), "xout": (2, 2, 5000, 20), "xinv": (20, 20, 2, 2),
              "xtext": ("left", 2, 20, 20), "xempty": ("", 2, 20, 20), "xsup": ("²", 2, 20, 20),
              "xfloat": ("2.5", "2.5", "20.4", "20.6"), "xfar": (-BIG, 2, 20, 20)}
    for name, (x1, y1, x2, y2) in coords.items():
        out[f"voc_{name}"] = voc([(1, "cup", x1, y1, x2, y2), (2, "bowl", 30, 10, 60, 40)]).encode()
    ids = {"rid31": INT31, "rid32": 2**31, "rid63": 2**63, "ridbig": BIG, "rid0": 0, "ridneg": -4,
           "ridtext": "one", "riddigits": HUGE_DIGITS, "ridsup": "²"}
    for name, rid in ids.items():
        out[f"voc_{name}"] = voc(rels=[(rid, 1, "left of", 2)]).encode()
    for name, bid in {"bid31": INT31, "bid32": 2**31, "bidbig": BIG, "bid0": 0}.items():
        out[f"voc_{name}"] = voc([(bid, "cup", 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40)],
                                 [(1, bid, "left of", 2)]).encode()
    out["voc_dupbox"] = voc([(1, "cup", 2, 2, 20, 20), (1, "bowl", 30, 10, 60, 40)]).encode()
    out["voc_duprel"] = voc(rels=[(1, 1, "left of", 2), (1, 2, "right of", 1)]).encode()
    out["voc_samerel"] = voc(rels=[(1, 1, "left of", 2), (2, 1, "left of", 2)]).encode()
    out["voc_dangling"] = voc(rels=[(1, 1, "left of", 9)]).encode()
    out["voc_self"] = voc(rels=[(1, 1, "left of", 1)]).encode()
    out["voc_unknownpred"] = voc(rels=[(1, 1, "frobnicates", 2)]).encode()
    out["voc_emptypred"] = voc(rels=[(1, 1, "", 2)]).encode()
    out["voc_contra"] = voc(rels=[(1, 1, "left of", 2), (2, 1, "right of", 2),
                                  (3, 2, "left of", 1)]).encode()
    out["voc_noname"] = voc([(1, "", 2, 2, 20, 20)], []).encode()
    out["voc_ctrlref"] = voc([(1, "cup&#1;", 2, 2, 20, 20)], []).encode()
    out["voc_surref"] = voc([(1, "cup&#xD800;", 2, 2, 20, 20)], []).encode()
    out["voc_ctrlraw"] = voc([(1, "cup\x01", 2, 2, 20, 20)], []).encode()
    out["voc_longlabel"] = voc([(1, "c" * 200_000, 2, 2, 20, 20)], []).encode()
    out["voc_hugeattr"] = voc(attrs=' verified="' + "yes" * 100_000 + '"').encode()
    robots = {"stampbig": f'stamp_ns="{BIG}"', "stampdigits": f'stamp_ns="{HUGE_DIGITS}"',
              "stampneg": 'stamp_ns="-5"', "dtinf": 'dt_ms="1e400"', "dtnan": 'dt_ms="nan"',
              "stamptext": 'stamp_ns="soon"'}
    for name, attr in robots.items():
        out[f"voc_{name}"] = voc(extra=f"<robot_position {attr}><x>0.1</x><y>0.2</y>"
                                       "<z>0.3</z></robot_position>").encode()
    out["voc_robotbig"] = voc(extra="<robot_position><x>1e400</x><y>0</y><z>0</z>"
                                    "</robot_position>").encode()
    out["voc_entity"] = (b'<?xml version="1.0"?><!DOCTYPE a [<!ENTITY x "xxxxxxxxxx">'
                         b'<!ENTITY y "&x;&x;&x;&x;&x;">]>' + voc([(1, "&y;", 2, 2, 20, 20)],
                                                                  []).encode())
    out["voc_deep"] = voc(extra="<a>" * 3000 + "</a>" * 3000).encode()
    out["voc_unknown"] = voc(extra="<mystery k='v'><deeper/></mystery>").encode()
    for k, data in enumerate(mutate(rng, good, 40)):
        out[f"voc_mut{k}"] = data
    return out


def json_family(rng: random.Random) -> dict[str, bytes]:
    """Reference-format JSON files, by case name."""
    def dump(doc: object) -> bytes:
        return json.dumps(doc).encode()

    box = {"label": "cup", "coordinates": {"x": 12, "y": 12, "width": 10, "height": 10}}
    good = dump(ref_json())
    out: dict[str, bytes] = {"json_ok": good, "json_empty": b"", "json_bom": b"\xef\xbb\xbf" + good,
                             "json_nul": b"\x00" + good, "json_garbage": _garbage(rng, 200),
                             "json_latin1": '[{"image": "x.png", "é": 1}]'.encode("latin-1"),
                             "json_deep": b"[" * 100_000 + b"]" * 100_000,
                             "json_deepdict": b'{"a":' * 50_000 + b"1" + b"}" * 50_000,
                             "json_digits": f'[{{"image": "x.png", "n": {HUGE_DIGITS}}}]'.encode(),
                             "json_nan": b'[{"image": "x.png", "annotations": [{"label": "a", '
                                         b'"coordinates": {"x": NaN, "y": 1, "width": 2, '
                                         b'"height": 2}}]}]'}
    for k, cut in enumerate(_truncations(rng, good, 3)):
        out[f"json_trunc{k}"] = cut
    for name, doc in {"dict": {"image": "x.png"}, "str": "x.png", "null": None, "num": 5,
                      "listnum": [1, 2], "listnull": [None], "imgnum": [{"image": 5}],
                      "imgbig": ref_json(image="9" * 5000), "imglist": ref_json(image=["x"])
                      }.items():
        out[f"json_{name}"] = dump(doc)
    wrong_boxes = {
        "annstr": "cup", "annnull": None, "boxnum": [5], "coordlist": [{"label": "a",
                                                                       "coordinates": [1, 2]}],
        "coordstr": [{"label": "a", "coordinates": {"x": "12", "y": "a", "width": 1,
                                                   "height": 1}}],
        "labeldict": [{"label": {"a": 1}, "coordinates": box["coordinates"]}],
        "labelnull": [{"label": None, "coordinates": box["coordinates"]}],
        "ctrl": [{"label": CTRL, "coordinates": box["coordinates"]}],
        "surrogate": [{"label": SURROGATE, "coordinates": box["coordinates"]}],
        "bool": [{"label": "a", "coordinates": {"x": True, "y": 1, "width": 1, "height": 1}}],
    }
    for name, anns in wrong_boxes.items():
        out[f"json_{name}"] = dump(ref_json(anns, []))
    numbers = {"bigint": (BIG, 10, 10, 10), "bigw": (12, 12, BIG, 10),
               "hugeint": (10**400, 1, 1, 1),
               "float": (1e300, 12, 10, 10), "neg": (12, 12, -10, 10), "zero": (12, 12, 0, 0),
               "outside": (5000, 12, 10, 10)}
    for name, (x, y, w, h) in numbers.items():
        out[f"json_{name}"] = dump(ref_json([{"label": "cup", "coordinates": {
            "x": x, "y": y, "width": w, "height": h}}], []))
    preds = {"predstr": "left of", "prednull": [None],
             "predctrl": [{"ID": "1", "subject_label": "cup", "object_label": "bowl",
                           "predicate": "left\x00of"}],
             "predsur": [{"ID": "1", "subject_label": "cup", "object_label": "bowl",
                          "predicate": "left \udfff"}],
             "predid31": [{"ID": str(INT31), "subject_label": "cup", "object_label": "bowl",
                           "predicate": "left of"}],
             "predidbig": [{"ID": BIG, "subject_label": "cup", "object_label": "bowl",
                            "predicate": "left of"}],
             "predidfloat": [{"ID": 1e300, "subject_label": "cup", "object_label": "bowl",
                              "predicate": "left of"}],
             "predunknown": [{"ID": "1", "subject_label": "spoon", "object_label": "bowl",
                              "predicate": "left of"}],
             "predlist": [{"ID": [1], "subject_label": ["cup"], "object_label": "bowl",
                           "predicate": ["left of"]}]}
    for name, p in preds.items():
        out[f"json_{name}"] = dump(ref_json(None, p))
    for k, data in enumerate(mutate(rng, good, 30)):
        out[f"json_mut{k}"] = data
    return out


def vg_family(rng: random.Random) -> dict[str, dict[str, bytes]]:
    """VG folders, by case name: file name -> bytes."""
    def dump(doc: object) -> bytes:
        return json.dumps(doc).encode()

    info = [{"image_id": 1, "width": 64, "height": 48, "file_name": "a.png", "url": "a.png"}]
    obj = {"object_id": 1, "x": 2, "y": 2, "w": 10, "h": 10, "names": ["cup"], "synsets": []}
    obj2 = {**obj, "object_id": 2, "x": 30, "names": ["bowl"]}
    rel = {"relationship_id": 1, "predicate": "left of", "subject_id": 1, "object_id": 2}
    graphs = [{"image_id": 1, "objects": [obj, obj2], "relationships": [rel]}]
    ok = {"image_data.json": dump(info), "scene_graphs.json": dump(graphs)}
    cases: dict[str, dict[str, bytes]] = {"vg_ok": ok, "vg_none": {},
                                          "vg_sg_empty": {**ok, "scene_graphs.json": b""}}
    wrong = {"dict": {"a": 1}, "null": None, "listnum": [1, "a", None, [1]]}
    for fname in ("image_data.json", "scene_graphs.json"):
        key = fname.split(".")[0].split("_")[0]
        for name, doc in wrong.items():
            cases[f"vg_{key}_{name}"] = {**ok, fname: dump(doc)}
        cases[f"vg_{key}_deep"] = {**ok, fname: b"[" * 100_000 + b"]" * 100_000}
        cases[f"vg_{key}_digits"] = {**ok, fname: f"[{HUGE_DIGITS}]".encode()}
        cases[f"vg_{key}_garbage"] = {**ok, fname: _garbage(rng, 100)}
    # Per-image faults: one folder, many images, each wrong in its own way.
    bad_info, bad_graphs = [], []
    image_faults = [
        {"width": "64"}, {"width": BIG}, {"width": 10**400}, {"width": -1}, {"width": None},
        {"width": 64.5}, {"width": True}, {"file_name": 7}, {"file_name": "../escape.png"},
        {"file_name": "/abs/path.png"}, {"file_name": CTRL + ".png"}, {"file_name": ".."},
        {"file_name": SURROGATE + ".png"}, {"image_id": [1]}, {"image_id": {"a": 1}},
        {"robot_position": {"x": 10**400, "y": 0, "z": 0}},
        {"robot_position": {"x": 1, "y": 2, "z": 3, "stamp_ns": "soon"}},
        {"robot_position": {"x": 1, "y": 2, "z": 3, "stamp_ns": BIG}},
        {"robot_position": [1, 2, 3]}, {"file_name": "dup.png"}, {"file_name": "dup.png"}]
    object_faults = [
        "x", None, [obj], [5], [None], [{**obj, "x": "2"}], [{**obj, "x": 10**400}],
        [{**obj, "w": BIG}], [{**obj, "names": [CTRL]}], [{**obj, "names": [SURROGATE]}],
        [{**obj, "names": {"a": 1}}], [{**obj, "object_id": [1]}], [{**obj, "x": float("nan")}],
        [obj, {**obj2, "object_id": 1}], [{**obj, "names": []}]]
    rel_faults = ["x", None, [5], [None], [{**rel, "subject_id": [1]}],
                  [{**rel, "subject_id": {"a": 1}}], [{**rel, "predicate": CTRL}],
                  [{**rel, "predicate": SURROGATE}], [{**rel, "predicate": None}],
                  [{**rel, "subject": "x", "subject_id": None}],
                  [{"relationship_id": 1, "predicate": "on", "subject": [1], "object": 5}],
                  [{**rel, "object_id": 99}], [{**rel, "relationship_id": BIG}], [rel, rel]]
    k = 1
    for fault in image_faults:
        bad_info.append({**info[0], "image_id": k, "file_name": f"i{k}.png", **fault})
        bad_graphs.append({"image_id": fault.get("image_id", k), "objects": [obj, obj2],
                           "relationships": [rel]})
        k += 1
    for fault in object_faults:
        bad_info.append({**info[0], "image_id": k, "file_name": f"o{k}.png"})
        bad_graphs.append({"image_id": k, "objects": fault, "relationships": []})
        k += 1
    for fault in rel_faults:
        bad_info.append({**info[0], "image_id": k, "file_name": f"r{k}.png"})
        bad_graphs.append({"image_id": k, "objects": [obj, obj2], "relationships": fault})
        k += 1
    bad_graphs += [5, None, "x", [1], {"objects": []}]
    cases["vg_sg_perimage"] = {"image_data.json": dump(bad_info),
                               "scene_graphs.json": dump(bad_graphs)}
    # The objects.json + relationships.json layout.
    objs = [{"image_id": 1, "objects": [obj, obj2]}]
    rels = [{"image_id": 1, "relationships": [{**rel, "subject": obj, "object": obj2}]}]
    for name, (o_doc, r_doc) in {
            "ok": (objs, rels), "dict": ({"a": 1}, rels), "listnum": ([1, None, "x"], rels),
            "relsdict": (objs, {"a": 1}), "relslist": (objs, [1, None, [2]]),
            "unhashable": ([{"image_id": [1], "objects": []}], rels),
            "relsunhashable": (objs, [{"image_id": {"a": 1}, "relationships": []}]),
            "objsnone": ([{"image_id": 1, "objects": None}], rels),
            "relsnone": (objs, [{"image_id": 1, "relationships": None}])}.items():
        cases[f"vg_objects_{name}"] = {"image_data.json": dump(info),
                                       "objects.json": dump(o_doc),
                                       "relationships.json": dump(r_doc)}
    cases["vg_objects_relsdeep"] = {"image_data.json": dump(info), "objects.json": dump(objs),
                                    "relationships.json": b"[" * 100_000}
    return cases


POSE_HEADER = "%time,field.header.stamp,field.pose.position.x,field.pose.position.y," \
              "field.pose.position.z\n"
T0 = 1_650_000_000_000_000_000


def pose_family(rng: random.Random) -> dict[str, bytes]:
    """Pose files, by case name."""
    good_rows = "".join(f"{T0 + k * 10_000_000},{T0 + k * 10_000_000},0.5,0.1,0.3\n"
                        for k in range(50))
    good = POSE_HEADER + good_rows
    bad_rows = [f"{BIG},{BIG},1,2,3", f"{HUGE_DIGITS},1,1,2,3", "1e400,1e400,1,2,3",
                f"{T0},{T0},1e400,2,3", f"{T0},{T0},nan,2,3", f"{T0},{T0},x,y,z",
                f"{T0},{T0},1", "", "9223372036854775808,9223372036854775808,1,2,3",
                "-9223372036854775809,-9223372036854775809,1,2,3",
                f'"{LONG_FIELD}",1,1,2,3', f"{T0},{T0},1,2,3,\x00"]
    out = {"pose_ok": good.encode(), "pose_empty": b"", "pose_header": POSE_HEADER.encode(),
           "pose_garbage": _garbage(rng, 400), "pose_bom": b"\xef\xbb\xbf" + good.encode(),
           "pose_utf16": good.encode("utf-16"),
           "pose_badrows": (POSE_HEADER + good_rows + "\n".join(bad_rows) + "\n").encode(),
           "pose_allbad": (POSE_HEADER + "\n".join(bad_rows) + "\n").encode(),
           "pose_longheader": (f"time,{LONG_FIELD},x,y,z\n1,2,3,4,5\n").encode(),
           "pose_longfield": (POSE_HEADER + f'{T0},"{LONG_FIELD}",1,2,3\n' + good_rows).encode(),
           "pose_unterminated": (POSE_HEADER + f'{T0},"{T0},1,2,3\n' + good_rows).encode(),
           "pose_tum_big": ("# t tx ty tz qx qy qz qw\n" + "\n".join(
               f"{v} 1 2 3 0 0 0 1" for v in ("1e300", "-1e300", "1e19", "9" * 40,
                                              "1650000000.5")) + "\n").encode(),
           "pose_secs_nsecs": ("time,header.stamp.secs,header.stamp.nsecs,pose.position.x,"
                               "pose.position.y,pose.position.z\n"
                               f"1,9223372036,999999999,1,2,3\n1,{BIG},5,1,2,3\n"
                               "1,1650000000,5,1,2,3\n").encode(),
           "pose_nocols": b"a,b,c\n1,2,3\n", "pose_onecol": b"12345\n",
           "pose_ctrl": (POSE_HEADER.replace("x,", "x\x01,") + good_rows).encode(),
           "pose_frameid": ("%time,field.header.stamp,field.header.frame_id,field.pose.position.x,"
                            "field.pose.position.y,field.pose.position.z\n"
                            f"{T0},{T0},base\x01\ud800link,1,2,3\n").encode("utf-8",
                                                                           "surrogatepass")}
    for k, cut in enumerate(_truncations(rng, good.encode(), 2)):
        out[f"pose_trunc{k}"] = cut
    for k, data in enumerate(mutate(rng, good.encode()[:600], 3)):
        out[f"pose_mut{k}"] = data
    return out


def stamp_family(rng: random.Random) -> dict[str, bytes]:
    """Image timestamp lists (``--image-stamps``), by case name."""
    return {"stamps_ok": b"image,stamp\nimg_a.png,1650000000.0\n",
            "stamps_big": f"img_a.png,{'9' * 30}\n".encode(),
            "stamps_digits": f"img_a.png,{HUGE_DIGITS}\n".encode(),
            "stamps_long": f'img_a.png,"{LONG_FIELD}"\n'.encode(),
            "stamps_bad": b"img_a.png,soon\nimg_b.png,later\n",
            "stamps_empty": b"", "stamps_garbage": _garbage(rng, 200),
            "stamps_euroc": f"#timestamp [ns],filename\n{BIG},img_a.png\n".encode()}


@dataclass
class Corpus:
    root: Path
    images: Path  # images with every malformed annotation beside them
    bad_images: Path  # broken and hostile image files, some with reference JSON beside them
    sources: Path  # annotation files only, for convert
    fifos: Path  # FIFOs named as images and annotation files
    vg_dirs: dict[str, Path] = field(default_factory=dict)
    pose_files: dict[str, Path] = field(default_factory=dict)
    stamp_files: dict[str, Path] = field(default_factory=dict)
    inputs: int = 0


def _write(path: Path, data: bytes) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(data)


def _links(folder: Path, image: bytes) -> int:
    """Symlink loops (stat gives ELOOP), a dangling link and a folder named like an image."""
    made = 0
    if hasattr(os, "symlink"):
        os.symlink("loop_a.png", folder / "loop_b.png")
        os.symlink("loop_b.png", folder / "loop_a.png")
        os.symlink("self.xml", folder / "self.xml")
        _write(folder / "self.png", image)
        os.symlink("nowhere.png", folder / "dangling.png")
        made += 4
    (folder / "dir.png").mkdir()
    (folder / "dir.xml").mkdir()
    _write(folder / "dir.png" / "inner.png", image)
    return made + 2


def _fifos(folder: Path, image: bytes) -> int:
    """FIFOs where files are expected: opening one for reading blocks forever."""
    _write(folder / "plain.png", image)
    if not hasattr(os, "mkfifo"):
        return 0
    os.mkfifo(folder / "fifo.xml")
    _write(folder / "fifo.png", image)
    os.mkfifo(folder / "pipe.png")
    os.mkfifo(folder / "pipe2.json")
    _write(folder / "pipe2.png", image)
    return 3


def build(root: Path, seed: int = SEED) -> Corpus:
    rng = random.Random(seed)
    corpus = Corpus(root, root / "images", root / "bad_images", root / "sources", root / "fifos")
    image = png_bytes()
    annotations = {**voc_family(rng), **json_family(rng)}
    for name, data in annotations.items():
        ext = ".xml" if name.startswith("voc_") else ".json"
        _write(corpus.images / f"{name}.png", image)
        _write(corpus.images / f"{name}{ext}", data)
        _write(corpus.sources / f"{name}{ext}", data)
    _write(corpus.sources / "x.png", image)  # the image the reference files name
    corpus.inputs += len(annotations)
    corpus.inputs += _links(corpus.images, image) + _fifos(corpus.fifos, image)
    bad = {"empty.png": b"", "garbage.png": _garbage(rng, 500), "trunc.png": image[:60],
           "bomb.png": bomb_png(), "bomb.jpg": bomb_jpeg(), "wide.png": bomb_png(2**31 - 1, 1),
           "text.jpg": b"just text", "9999999999999999999.png": image,
           "9999999999.999999999.png": image, "9999999999999.png": image,
           "9999999999999999.png": image, "9999999999_999999999.png": image,
           "1650000000000000000.png": image}
    for name, data in bad.items():
        _write(corpus.bad_images / name, data)
        stem = os.path.splitext(name)[0]
        _write(corpus.bad_images / f"{stem}.json", json.dumps(ref_json(image=name)).encode())
    corpus.inputs += len(bad)
    for name, files in vg_family(rng).items():
        folder = root / "vg" / name
        folder.mkdir(parents=True)
        for fname, data in files.items():
            _write(folder / fname, data)
        corpus.vg_dirs[name] = folder
        corpus.inputs += max(1, len(files))
    for name, data in pose_family(rng).items():
        corpus.pose_files[name] = root / "poses" / f"{name}.csv"
        _write(corpus.pose_files[name], data)
    if hasattr(os, "mkfifo"):
        corpus.pose_files["pose_fifo"] = root / "poses" / "fifo.csv"
        os.mkfifo(corpus.pose_files["pose_fifo"])
    for name, data in stamp_family(rng).items():
        corpus.stamp_files[name] = root / "stamps" / f"{name}.csv"
        _write(corpus.stamp_files[name], data)
    corpus.inputs += len(corpus.pose_files) + len(corpus.stamp_files)
    return corpus


def tree_digest(root: Path, exclude: tuple[Path, ...] = ()) -> dict[str, str]:
    """Path -> content hash for everything under root, without following links or opening
    FIFOs (a loop or a pipe must not hang the check itself)."""
    out: dict[str, str] = {}
    skip = {os.path.abspath(p) for p in exclude}
    for folder, dirs, files in os.walk(root):
        dirs[:] = [d for d in dirs if os.path.abspath(os.path.join(folder, d)) not in skip]
        for name in files + [d for d in dirs if os.path.islink(os.path.join(folder, d))]:
            path = os.path.join(folder, name)
            if os.path.abspath(path) in skip:
                continue
            st = os.lstat(path)
            rel = os.path.relpath(path, root)
            if stat.S_ISLNK(st.st_mode):
                out[rel] = "link:" + os.readlink(path)
            elif stat.S_ISREG(st.st_mode):
                with open(path, "rb") as fh:
                    out[rel] = hashlib.sha256(fh.read()).hexdigest()
            else:
                out[rel] = f"special:{stat.S_IFMT(st.st_mode)}"
    return out


def non_utf8_folder(root: Path) -> bytes:
    """An image folder whose own name and whose file names hold bytes that are not UTF-8 (as
    a Latin-1 system writes them); returns its path as bytes."""
    folder = os.path.join(os.fsencode(root), b"frames\xff\xfe")
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, b"caf\xe9.png"), "wb") as fh:
        fh.write(png_bytes())
    with open(os.path.join(folder, b"caf\xe9.xml"), "wb") as fh:
        fh.write(voc([(1, "cup", 2, 2, 20, 20), (2, "bowl\u00e9", 30, 10, 60, 40)]).encode())
    return folder


SPARSE_SIZE = 3 * 1024**3  # 3 GiB, sparse: no disk used, but every reader sees its size


def sparse_huge_folder(root: Path) -> Path:
    """Two frames, the first with a 3 GiB sparse annotation file (``.xml``), the second with
    a 3 GiB sparse reference ``.json`` beside a good VOC file of a third frame."""
    folder = root / "sparse"
    folder.mkdir(parents=True, exist_ok=True)
    for stem in ("a", "b", "c"):
        _write(folder / f"{stem}.png", png_bytes())
    for name in ("a.xml", "b.json"):
        with open(folder / name, "wb") as fh:
            fh.truncate(SPARSE_SIZE)
    _write(folder / "c.xml", voc().encode())
    return folder


def big_png(width: int, height: int, mode: str = "L") -> bytes:
    """A real, decodable PNG of ``width`` x ``height`` (a few hundred kB: flat pixels; mode
    "1" decodes fastest). 13400 x 13400 is above Pillow's own error limit (2 x 89.5 M pixels)
    and within the project's (16384 x 16384)."""
    buf = io.BytesIO()
    Image.new(mode, (width, height), 1 if mode == "1" else 128).save(buf, "PNG",
                                                                     compress_level=1)
    return buf.getvalue()


def big_jpeg(width: int, height: int) -> bytes:
    """A flat grey JPEG of ``width`` x ``height``: readers that decode it DCT-scaled (draft
    mode) touch a 64th of its pixels."""
    buf = io.BytesIO()
    Image.new("L", (width, height), 128).save(buf, "JPEG", quality=20)
    return buf.getvalue()


def truncated_jpeg(size: tuple[int, int] = (64, 48)) -> bytes:
    """A JPEG cut in its entropy-coded data: the header reads, the decode fails."""
    buf = io.BytesIO()
    Image.effect_noise(size, 60).convert("RGB").save(buf, "JPEG", quality=90)
    data = buf.getvalue()
    return data[:len(data) * 2 // 3]


def sequence_folder(root: Path, frames: dict[str, bytes]) -> Path:
    """A sequence: ``f0.png`` labelled (three boxes, verified) and then ``frames`` (name ->
    image bytes), unlabelled, in name order."""
    folder = root / "seq"
    good = png_bytes((64, 48))
    _write(folder / "f0.png", good)
    _write(folder / "f0.xml", voc([(1, "cup", 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40),
                                   (3, "spoon", 5, 25, 25, 45)], [],
                                  attrs=' verified="yes"').encode())
    for name, data in frames.items():
        _write(folder / name, data)
    return folder


def crowded_folder(root: Path, n: int, rels: int = 0, name: str = "crowd") -> Path:
    """One 640x480 frame with ``n`` boxes (crowded_voc) and, when ``rels``, that many
    'left of' relations between box k and box k+1 (some contradict the layout)."""
    folder = root / f"{name}{n}"
    _write(folder / "f.png", png_bytes((640, 480)))
    text = crowded_voc(n)
    if rels:
        extra = "".join(f"<relation><id>{k + 1}</id><subject_id>{k + 1}</subject_id>"
                        f"<predicate>left of</predicate><object_id>{k + 2}</object_id>"
                        "</relation>" for k in range(min(rels, n - 1)))
        text = text.replace("</annotation>", extra + "</annotation>")
    _write(folder / "f.xml", text.encode())
    return folder


TEN_MB_LABEL = "c" * (10 * 1024 * 1024)  # over libxml2's 10,000,000-byte text node limit


def long_label_folder(root: Path) -> Path:
    """Frames whose labels are far too long: ``a`` a reference JSON with a 10 MiB label (and a
    second box, so suggest has a pair), ``b`` a VOC file with a 1.2 M-character predicate and
    label (readable; Pillow refuses to draw text over 1 M characters)."""
    folder = root / "long"
    for stem in ("a", "b"):
        _write(folder / f"{stem}.png", png_bytes())
    _write(folder / "a.json", json.dumps(ref_json(
        [{"label": TEN_MB_LABEL, "coordinates": {"x": 12, "y": 12, "width": 10, "height": 10}},
         {"label": "bowl", "coordinates": {"x": 45, "y": 25, "width": 20, "height": 20}}],
        [], image="a.png")).encode())
    long = "p" * 1_200_000
    _write(folder / "b.xml", voc([(1, long, 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40)],
                                 [(1, 1, long, 2)]).encode())
    return folder


def camera_family(root: Path) -> dict[str, Path]:
    """Camera files that are not cameras, by case name."""
    folder = root / "cameras"
    head = "image_width: 64\nimage_height: 48\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: ["
    cases = {
        "unclosed_lines.yaml": (head + "1,\n" * 200_000).encode(),  # the 73 s hang
        "unclosed_line.yaml": (head + "1," * 60_000).encode(),
        "deep.yaml": (head + "[" * 50_000).encode(),
        "binary.yaml": b"\x00\xff" * 500,
        "latin1.yaml": "camera_matrix: caf\xe9\n".encode("latin-1"),
        "huge_values.json": json.dumps({"format": "labelimg-rel-camera", "version": 1,
                                        "P": [[1e308, 0, 0, 0], [0, 1e308, 0, 0],
                                              [0, 0, 1, 0]]}).encode(),
        "empty.yaml": b"",
    }
    out = {}
    for name, data in cases.items():
        _write(folder / name, data)
        out[name] = folder / name
    if hasattr(os, "mkfifo"):
        os.mkfifo(folder / "fifo.yaml")
        out["fifo.yaml"] = folder / "fifo.yaml"
    return out


def truncated_bags(root: Path) -> dict[str, Path]:
    """ROS 2 recordings written with rosbags' own writer (2000 PoseStamped, 5 JPEG frames),
    then damaged: a ``.mcap`` cut to 8 bytes, a ``.db3`` missing its last 100 bytes, each also
    cut in half, and a recording folder whose ``metadata.yaml`` names a cut ``.db3``. Needs
    the [ros] extra (rosbags)."""
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_HUMBLE)
    t = ts.types
    whole: dict[str, Path] = {}
    for kind, plugin in (("mcap", StoragePlugin.MCAP), ("db3", StoragePlugin.SQLITE3)):
        folder = root / f"rec_{kind}"
        writer = Writer(folder, version=9, storage_plugin=plugin)
        writer.open()
        poses = writer.add_connection("/pose", "geometry_msgs/msg/PoseStamped", typestore=ts)
        images = writer.add_connection("/cam", "sensor_msgs/msg/CompressedImage", typestore=ts)
        jpeg = io.BytesIO()
        Image.new("RGB", (32, 24), (90, 120, 150)).save(jpeg, "JPEG")
        for k in range(2000):
            ns = T0 + k * 20_000_000
            header = t["std_msgs/msg/Header"](
                stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                frame_id="base_link")
            pose = t["geometry_msgs/msg/Pose"](
                position=t["geometry_msgs/msg/Point"](x=0.5, y=0.1, z=0.3 + k * 1e-3),
                orientation=t["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0))
            msg = t["geometry_msgs/msg/PoseStamped"](header=header, pose=pose)
            writer.write(poses, ns, ts.serialize_cdr(msg, msg.__msgtype__))
            if k % 400 == 0:
                img = t["sensor_msgs/msg/CompressedImage"](
                    header=header, format="jpeg",
                    data=np.frombuffer(jpeg.getvalue(), dtype=np.uint8))
                writer.write(images, ns, ts.serialize_cdr(img, img.__msgtype__))
        writer.close()
        whole[kind] = next(folder.glob(f"*.{kind}"))
    out: dict[str, Path] = {}
    for kind, path in whole.items():
        data = path.read_bytes()
        cuts = {"mcap": {"8": data[:8], "half": data[:len(data) // 2]},
                "db3": {"tail": data[:-100], "half": data[:len(data) // 2]}}[kind]
        for cut, part in cuts.items():
            out[f"{kind}_{cut}"] = root / f"cut_{cut}.{kind}"
            _write(out[f"{kind}_{cut}"], part)
    folder = root / "rec_db3"
    db3 = whole["db3"]
    db3.write_bytes(db3.read_bytes()[:-100])
    out["folder_db3_tail"] = folder
    return out


def vg_import_folder(root: Path, long_name: bool = False, big_objects: int = 0) -> Path:
    """A VG folder of three images; with ``long_name`` the second one's file_name has 300
    characters (longer than a file system's 255-byte names), with ``big_objects`` the third
    holds that many objects (a large annotation file, for a write that runs out of space)."""
    folder = root / "vg_in"
    info, graphs = [], []
    for k in (1, 2, 3):
        name = ("n" * 296 + ".png") if long_name and k == 2 else f"img{k}.png"
        info.append({"image_id": k, "width": 640, "height": 480, "file_name": name})
        count = big_objects if k == 3 and big_objects else 2
        objects = [{"object_id": k * 100_000 + j, "x": j % 600, "y": 10, "w": 20, "h": 20,
                    "names": ["cup" if j % 2 else "bowl"], "synsets": []} for j in range(count)]
        rels = [{"relationship_id": k, "predicate": "left of",
                 "subject_id": objects[0]["object_id"], "object_id": objects[1]["object_id"]}]
        graphs.append({"image_id": k, "objects": objects, "relationships": rels})
    _write(folder / "image_data.json", json.dumps(info).encode())
    _write(folder / "scene_graphs.json", json.dumps(graphs).encode())
    return folder


def fsize_limit(max_bytes: int):
    """A child-process setup that makes every file larger than ``max_bytes`` fail to write
    (EFBIG, as a full disk fails with ENOSPC): RLIMIT_FSIZE, with SIGXFSZ ignored so the
    write returns an error instead of killing the process."""
    import resource
    import signal

    def setup() -> None:
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (max_bytes, max_bytes))

    return setup


def stale_temps(folder: Path, age_s: float = 120.0) -> dict[str, Path]:
    """Leftovers of killed writes in ``folder``: our own temp file (``.NAME.XXXXXXXX.tmp``)
    ``age_s`` old, the same one a second old, and a foreign file that only looks alike."""
    folder.mkdir(parents=True, exist_ok=True)
    files = {"stale": folder / ".a.xml.k3j9x0qz.tmp", "young": folder / ".b.xml.p0q9r8s7.tmp",
             "foreign": folder / ".notes.tmp"}
    for path in files.values():
        path.write_bytes(b"<annotation>")
    old = time.time() - age_s
    os.utime(files["stale"], (old, old))
    os.utime(files["foreign"], (old, old))
    return files


def cyclic_vg_folder(root: Path) -> Path:
    """A VG folder whose ids loop and repeat: relationships in a cycle (1 -> 2 -> 3 -> 1) and
    onto themselves, an object id used by two images, an image listed twice in image_data and
    in scene_graphs, and a relationship whose subject is the relationship's own id."""
    folder = root / "vg_cyclic"
    info = [{"image_id": k, "width": 64, "height": 48, "file_name": f"c{k}.png"}
            for k in (1, 2)] + [{"image_id": 1, "width": 64, "height": 48,
                                 "file_name": "again.png"}]
    objs = [{"object_id": k, "x": 5 * k, "y": 5, "w": 4, "h": 4, "names": [f"o{k}"],
             "synsets": []} for k in (1, 2, 3)]
    cycle = [{"relationship_id": 10 + k, "predicate": "next to", "subject_id": k,
              "object_id": k % 3 + 1} for k in (1, 2, 3)]
    loops = [{"relationship_id": 20, "predicate": "on", "subject_id": 2, "object_id": 2},
             {"relationship_id": 1, "predicate": "near", "subject_id": 1, "object_id": 1}]
    graphs = [{"image_id": 1, "objects": objs, "relationships": cycle + loops},
              {"image_id": 2, "objects": objs[:1], "relationships": cycle},
              {"image_id": 1, "objects": objs, "relationships": cycle}]
    _write(folder / "image_data.json", json.dumps(info).encode())
    _write(folder / "scene_graphs.json", json.dumps(graphs).encode())
    return folder


def without_root_override():
    """A child-process setup under which folder and file modes bind root too: drops
    CAP_DAC_OVERRIDE and CAP_DAC_READ_SEARCH from the bounding set before exec (Linux), so a
    read-only folder is read-only for the command as it is for a user. None elsewhere."""
    import ctypes
    import sys

    if not sys.platform.startswith("linux"):
        return None
    libc = ctypes.CDLL(None, use_errno=True)

    def setup() -> None:
        for cap in (1, 2):  # CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH
            libc.prctl(24, cap, 0, 0, 0)  # PR_CAPBSET_DROP

    return setup


YOLO_GOOD = b"0 0.5 0.5 0.25 0.25\n1 0.2 0.3 0.1 0.1\n"


def yolo_family(rng: random.Random) -> dict[str, bytes]:
    """YOLO box files that are wrong for a folder of two classes (each must be refused)."""
    out = {
        "too_few_fields": b"0 0.5 0.5 0.25\n",
        "segment_polygon": b"0 0.1 0.1 0.2 0.1 0.2 0.2\n",
        "score_column": b"0 0.5 0.5 0.2 0.2 0.93\n",
        "class_beyond_names": b"2 0.5 0.5 0.2 0.2\n",
        "negative_class": b"-1 0.5 0.5 0.2 0.2\n",
        "huge_class": str(BIG).encode() + b" 0.5 0.5 0.2 0.2\n",
        "float_class": b"0.0 0.5 0.5 0.2 0.2\n",
        "nan": b"0 nan 0.5 0.2 0.2\n",
        "inf": b"0 0.5 inf 0.2 0.2\n",
        "overflow": b"0 0.5 0.5 1e400 0.2\n",
        "huge_digits": b"0 " + HUGE_DIGITS.encode() + b" 0.5 0.2 0.2\n",
        "negative_size": b"0 0.5 0.5 -0.2 0.2\n",
        "outside": b"0 3.5 3.5 0.2 0.2\n",
        "no_area": b"0 0.5 0.5 0 0\n",
        "words": b"cup 0.5 0.5 0.2 0.2\n",
        "not_utf8": b"0 0.5 0.5 0.2 0.2\n\xff\xfe\n",
        "nul": b"0 0.5\x00 0.5 0.2 0.2\n",
        "superscript_digit": "\u00b2 0.5 0.5 0.2 0.2\n".encode(),
    }
    for i, data in enumerate(_truncations(rng, YOLO_GOOD, 3)):
        if len(data.split(b"\n")[-1].split()) not in (0, 5):
            out[f"truncated_{i}"] = data
    return out


def yolo_classes_family() -> dict[str, bytes]:
    """classes.txt files that cannot name the class indices."""
    return {"empty": b"", "blank_lines": b"\n\n", "hole": b"cup\n\nplate\n",
            "duplicate": b"cup\ncup\n", "control": CTRL.encode() + b"\nplate\n",
            "not_utf8": b"cup\n\xff\n"}


def coco_doc(images: object = None, annotations: object = None, categories: object = None,
             **extra: object) -> dict:
    doc = {"images": [{"id": 1, "file_name": "a.png", "width": 64, "height": 48}]
           if images is None else images,
           "annotations": [{"id": 1, "image_id": 1, "category_id": 1, "bbox": [1, 2, 10, 20]}]
           if annotations is None else annotations,
           "categories": [{"id": 1, "name": "cup"}] if categories is None else categories}
    doc.update(extra)
    return doc


def coco_family() -> dict[str, bytes]:
    """COCO files that are no instances document at all: each must be refused whole."""
    def enc(doc: object) -> bytes:
        return json.dumps(doc).encode()
    return {
        "empty": b"", "garbage": b"\x00\xff{[", "truncated": enc(coco_doc())[:-7],
        "a_list": b"[]", "no_images": enc({"annotations": [], "categories": []}),
        "images_not_list": enc(coco_doc(images={"id": 1})),
        "no_categories": enc({"images": [], "annotations": []}),
        "category_not_object": enc(coco_doc(categories=["cup"])),
        "category_control": enc(coco_doc(categories=[{"id": 1, "name": CTRL}])),
        "category_surrogate": enc(coco_doc(categories=[{"id": 1, "name": SURROGATE}])),
        "predicates_not_list": enc(coco_doc(predicates={"1": "on"})),
        "deep": b"[" * 100_000 + b"]" * 100_000,
        "huge_digits": b'{"images": [], "categories": [], "annotations": [' + HUGE_DIGITS.encode()
                       + b"]}",
        "not_utf8": b'{"images": "\xff"}',
    }


def coco_bad_items() -> dict[str, dict]:
    """COCO files whose one image or annotation is wrong: skipped and named, the rest kept."""
    good = {"id": 2, "image_id": 1, "category_id": 1, "bbox": [30, 2, 10, 20]}
    return {
        "nan_bbox": coco_doc(annotations=[good, {**good, "id": 3,
                                                  "bbox": [float("nan"), 1, 2, 3]}]),
        "huge_bbox": coco_doc(annotations=[good, {**good, "id": 3, "bbox": [BIG, 1, 2, 3]}]),
        "short_bbox": coco_doc(annotations=[good, {**good, "id": 3, "bbox": [1, 2]}]),
        "no_area": coco_doc(annotations=[good, {**good, "id": 3, "bbox": [1, 2, 0, 3]}]),
        "unknown_category": coco_doc(annotations=[good, {**good, "id": 3, "category_id": 9}]),
        "unknown_image": coco_doc(annotations=[good, {**good, "id": 3, "image_id": 9}]),
        "duplicate_id": coco_doc(annotations=[good, {**good, "bbox": [1, 2, 3, 4]}]),
        "dangling_relation": coco_doc(annotations=[good], predicates=[{"id": 1, "name": "on"}],
                                      relationships=[{"id": 1, "image_id": 1, "subject_ann_id": 2,
                                                      "predicate_id": 1, "object_ann_id": 77}]),
        "bad_image": coco_doc(images=[{"id": 1, "file_name": "a.png", "width": 64, "height": 48},
                                      {"id": 2, "file_name": "b.png", "width": -4, "height": 48}],
                              annotations=[good]),
    }


def labelme_family() -> dict[str, bytes]:
    """labelme files that cannot be read (each refused whole, naming the file)."""
    def doc(shapes: object = None, **over: object) -> bytes:
        base = {"shapes": [{"label": "cup", "points": [[1, 2], [20, 30]],
                            "shape_type": "rectangle"}] if shapes is None else shapes,
                "imagePath": "a.png", "imageWidth": 64, "imageHeight": 48}
        base.update(over)
        return json.dumps(base).encode()

    def one(**shape: object) -> bytes:
        return doc([{"label": "cup", "points": [[1, 2], [20, 30]], "shape_type": "rectangle",
                     **shape}])
    return {
        "shapes_not_list": doc({"a": 1}), "shape_not_object": doc(["cup"]),
        "no_label": doc([{"points": [[1, 2], [3, 4]], "shape_type": "rectangle"}]),
        "three_points": one(points=[[1, 2], [3, 4], [5, 6]]),
        "nan_point": one(points=[[float("nan"), 2], [3, 4]]),
        "huge_point": one(points=[[BIG, 2], [3, 4]]),
        "text_point": one(points=[["a", 2], [3, 4]]),
        "label_control": one(label=CTRL), "label_surrogate": one(label=SURROGATE),
        "no_width": doc(imageWidth=None), "huge_height": doc(imageHeight=BIG),
        "bool_width": doc(imageWidth=True),
    }


LABELME_GOOD = json.dumps({"shapes": [{"label": "cup", "points": [[1, 2], [20, 30]],
                                       "shape_type": "rectangle"}],
                           "imagePath": "good_labelme.png", "imageWidth": 64,
                           "imageHeight": 48}).encode()


def detector_folder(root: Path, seed: int = SEED) -> tuple[Path, set[str]]:
    """One image folder holding every malformed YOLO and labelme file of the families above,
    each beside its own image, with a good file of each and LabelImg's classes.txt: what every
    reader (window, check, stats, export, suggest) meets in a folder moved from another tool.
    Returns the folder and the names of the bad annotation files."""
    folder = root / "detector"
    image = png_bytes()
    bad: set[str] = set()
    _write(folder / "classes.txt", b"cup\nplate\n")
    for case, data in yolo_family(random.Random(seed)).items():
        _write(folder / f"yolo_{case}.png", image)
        _write(folder / f"yolo_{case}.txt", data)
        bad.add(f"yolo_{case}.txt")
    for case, data in labelme_family().items():
        _write(folder / f"labelme_{case}.png", image)
        _write(folder / f"labelme_{case}.json", data)
        bad.add(f"labelme_{case}.json")
    _write(folder / "good_yolo.png", image)
    _write(folder / "good_yolo.txt", YOLO_GOOD)
    _write(folder / "good_labelme.png", image)
    _write(folder / "good_labelme.json", LABELME_GOOD)
    return folder, bad
