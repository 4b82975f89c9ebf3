"""The export's fast paths give exactly what the slow ones give.

voc_vg_record reads the VG fields straight from the parsed tree; for every file (the writer's
layout, LabelImg's, and mutants of both) it must return the record that the VOC reader's
parse_voc_light + vg_record return, or refuse with the reader's reason. The JSON text must be
the same bytes with orjson and with the standard library alone."""

import copy
import json
import math
import os
import random
import struct

import pytest
from lxml import etree

from labelimg_rel import export
from labelimg_rel.camera_io import load_camera
from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.export import ExportOptions, export_vg
from labelimg_rel.formats import fast_json, vg
from labelimg_rel.formats.fast_json import float_json, json_text
from labelimg_rel.formats.vg import vg_record
from labelimg_rel.formats.vg_from_voc import _plain_record, voc_vg_record
from labelimg_rel.formats.voc import parse_voc_light, parse_xml_bytes, to_voc_bytes
from labelimg_rel.model import ImageAnnotation, LabelSet, RobotPosition
from labelimg_rel.paths import load_label_set
from tests.conftest import make_image
from tests.fuzz_corpus import voc_family

LABELS = ["cup", "caf\u00e9 \u2615", "{0} {}", "100% %d %s", 'quote " \\ back', "\u65e5\u672c"]
PREDICATES = ["left of", "on", "50% {1}", "\u4e0a"]
SPICE = [None, "", " ", " 3 ", "0", "-1", "2", "2147483647", "2147483648", "1e1", "nan", "inf",
         "-0", "1_0", "\u0663", "\u00b2", "10.5", "10.4999", "0.5", "abc", "64", "48",
         str(2**63), "1" + "0" * 5000, "left of", "  on  "]
FIELDS = ("id", "name", "xmin", "ymin", "xmax", "ymax", "subject_id", "predicate",
          "object_id", "width", "height", "depth", "x", "y", "z")


def reading(fn, data):
    try:
        return fn(data, "f.xml")
    except AnnotationFileError as exc:
        return ("refused", str(exc))


def by_reader(data, path):
    return vg_record(*parse_voc_light(data, path))


def fast_path_taken(data) -> bool:
    try:
        return _plain_record(parse_xml_bytes(data, "f.xml"), "f.xml") is not None
    except (AnnotationFileError, ValueError, TypeError, KeyError):
        return False


def annotation(rng: random.Random) -> ImageAnnotation:
    ann = ImageAnnotation(filename="f.png", width=64, height=48, verified=rng.random() < 0.5)
    for _ in range(rng.randrange(0, 5)):
        x, y = rng.uniform(0, 40), rng.uniform(0, 30)
        ann.add_box(rng.choice(LABELS), (x, y, x + rng.uniform(1, 20), y + rng.uniform(1, 15)))
    ids = list(ann.boxes)
    for _ in range(rng.randrange(0, 7) if len(ids) > 1 else 0):
        s, o = rng.sample(ids, 2)
        predicate = rng.choice(PREDICATES)
        if ann.find_relation(s, predicate, o) is None:
            ann.add_relation(s, predicate, o)
    if rng.random() < 0.3:
        ann.robot_position = RobotPosition(0.5, -0.25, 1e-5, stamp_ns=rng.choice([None, 7]))
    return ann


def mutant(rng: random.Random, data: bytes) -> bytes:
    """The file with one to three element-level changes (values, layout, comments, ids)."""
    root = etree.fromstring(data)
    for _ in range(rng.randrange(1, 4)):
        elements = [e for e in root.iter() if isinstance(e.tag, str)]
        el = rng.choice(elements)
        op = rng.randrange(9)
        if op < 3:
            fields = [e for e in elements if e.tag in FIELDS] or elements
            rng.choice(fields).text = rng.choice(SPICE)
        elif op == 3 and el is not root:
            el.getparent().remove(el)
        elif op == 4 and el is not root:
            el.addnext(copy.deepcopy(el))
        elif op == 5:
            el.insert(rng.randrange(len(el) + 1), etree.Comment("c"))
        elif op == 6 and len(el) > 1:
            el.append(el[0])  # the first child moves to the end
        elif op == 7:
            for obj_id in root.iterfind("object/id"):
                obj_id.getparent().remove(obj_id)  # LabelImg: no ids
        else:
            rng.choice([root, *root]).append(etree.fromstring(
                rng.choice(["<flag>ambiguous</flag>", "<occluded>0</occluded>", "<size/>",
                            "<relation><id>9</id><subject_id>1</subject_id><predicate>on"
                            "</predicate><object_id>2</object_id></relation>"])))
    return etree.tostring(root)


def test_the_fast_reading_is_the_readers_on_writer_files_and_their_mutants():
    rng = random.Random(20240611)
    fast = 0
    for i in range(1500):
        data = to_voc_bytes(annotation(rng))
        if i % 2:
            data = mutant(rng, data)
        fast += fast_path_taken(data)
        assert reading(voc_vg_record, data) == reading(by_reader, data), data
    assert 750 < fast < 1500  # every writer file, and some mutants, took the fast path


@pytest.mark.parametrize("name", sorted(voc_family(random.Random(0))))
def test_the_fast_reading_is_the_readers_on_the_fuzz_corpus(name):
    data = voc_family(random.Random(0))[name]
    data = data.encode() if isinstance(data, str) else data
    assert reading(voc_vg_record, data) == reading(by_reader, data)


def test_labelimg_files_take_the_fast_path():
    ann = annotation(random.Random(3))
    ann.relations.clear()
    data = to_voc_bytes(ann)
    for obj_id in (root := etree.fromstring(data)).iterfind("object/id"):
        obj_id.getparent().remove(obj_id)
    data = etree.tostring(root)
    assert fast_path_taken(data)
    assert voc_vg_record(data, "f.xml") == by_reader(data, "f.xml")


@pytest.mark.skipif(not fast_json.FAST_JSON, reason="orjson is the optional [fast] extra")
def test_floats_are_written_as_orjson_writes_them():
    import orjson

    rng = random.Random(5)
    values = [0.512, 1e-5, 1.5e-7, 1e15, 1e16, 1e22, -0.0, 0.0, 5e-324, 1.7976931348623157e308,
              123456789012345.67, 0.1 + 0.2, 100.0, -2e-6, float("nan"), float("inf")]
    values += [struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0]
               for _ in range(20000)]
    values += [10 ** rng.uniform(-25, 25) for _ in range(20000)]
    for value in values:
        assert float_json(value) == orjson.dumps(value).decode(), value
    assert float_json(float("nan")) == "null" and math.isnan(float("nan"))


def test_json_text_is_the_same_with_the_standard_library(monkeypatch):
    docs = ["caf\u00e9 \u2615 \u2028 \x00\x1f\x7f", {"\u65e5": [1, None, True, "x\ud800y"]},
            "lone \udcff surrogate", {"label_to_idx": {"cup": 1, "\u00e9": 2}}]
    fast = [json_text(d) for d in docs]
    monkeypatch.setattr(fast_json, "_orjson", None)
    assert [json_text(d) for d in docs] == fast
    assert [json.loads(t) for t in fast] == docs


def awkward_dataset(tmp_path, demo_data) -> Dataset:
    """The demo frames relabelled with labels JSON and %-templates trip over, positions whose
    floats the two JSON libraries spell differently, and (where the file system allows) an
    image name that is not UTF-8."""
    ds = Dataset(demo_data["images"], demo_data["labels"])
    rng = random.Random(11)
    for k, name in enumerate(ds.images):
        ann, _ = ds.load(name)
        if ann is None:
            continue
        for box in ann.boxes.values():
            box.label = rng.choice(LABELS)
        for rel in ann.relations.values():
            rel.predicate = rng.choice(PREDICATES)
        if k % 2:
            ann.robot_position = RobotPosition(1e-5, -1.5e-7, 1e16, stamp_ns=k)
        ds.save(name, ann, force=True)
    try:
        make_image(os.path.join(os.fsencode(demo_data["images"]), b"\xff.png"), (480, 270))
    except (OSError, ValueError):
        pass  # a file system that insists on UTF-8 names
    return Dataset(demo_data["images"], demo_data["labels"])


def test_the_export_files_are_the_same_with_the_standard_library(demo_data, tmp_path,
                                                                 monkeypatch):
    ds = awkward_dataset(tmp_path, demo_data)
    opts = ExportOptions(include_unlabelled=True, camera=load_camera(demo_data["camera"]))
    outputs = []
    orjson = fast_json._orjson
    for fast in (True, False):
        monkeypatch.setattr(fast_json, "_orjson", orjson if fast else None)
        vg._ENCODED.clear()  # texts encoded by the other library must not be reused
        vg._PREDICATE.clear()
        out = tmp_path / f"vg-{fast}"
        export_vg(ds, str(out), load_label_set(), opts)
        outputs.append({n: (out / n).read_bytes() for n in sorted(os.listdir(out))})
    assert outputs[0] == outputs[1]
    entries = json.loads(outputs[0]["image_data.json"])
    assert {e["robot_position"]["x"] for e in entries if e["robot_position"]} == {1e-5}
    assert "caf\u00e9".encode() in outputs[0]["objects.json"]


def test_parallel_export_with_awkward_labels_is_the_same(demo_data, tmp_path, monkeypatch):
    ds = awkward_dataset(tmp_path, demo_data)
    export_vg(ds, str(tmp_path / "seq"), LabelSet())
    monkeypatch.setattr(export, "PARALLEL_MIN", 1)
    monkeypatch.setattr(export, "PARALLEL_CHUNK", 2)
    export_vg(ds, str(tmp_path / "par"), LabelSet())
    for name in os.listdir(tmp_path / "seq"):
        assert (tmp_path / "par" / name).read_bytes() == (tmp_path / "seq" / name).read_bytes()
