"""The export's light VOC reading (parse_voc_light, no relation model) accepts exactly what
parse_voc accepts, with the same boxes and relations, and refuses the rest with parse_voc's
reason; labels that JSON or the id templates could trip over survive the export."""

import json
import random

import pytest

from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.export import export_vg
from labelimg_rel.formats.voc import parse_voc, parse_voc_light
from labelimg_rel.model import LabelSet
from tests.conftest import make_image
from tests.fuzz_corpus import voc_family


def obj(i, name, x=10):
    return (f"<object><id>{i}</id><name>{name}</name><bndbox><xmin>{x}</xmin><ymin>5</ymin>"
            f"<xmax>{x + 20}</xmax><ymax>40</ymax></bndbox></object>")


def rel(s, p, o, rid=None, tags=("subject_id", "object_id")):
    a, b = tags
    ident = f"<id>{rid}</id>" if rid is not None else ""
    return f"<relation>{ident}<{a}>{s}</{a}><predicate>{p}</predicate><{b}>{o}</{b}></relation>"


TWO = obj(1, "a") + obj(2, "b", 40)
CASES = {
    "plain": TWO + rel(1, "left of", 2, 1) + rel(2, "right of", 1, 2),
    "no_ids": TWO + rel(1, "x", 2) + rel(2, "y", 1),
    "mixed_ids": TWO + rel(1, "x", 2) + rel(2, "y", 1, 5),
    "mixed_clash": TWO + rel(1, "x", 2) + rel(2, "y", 1, 1),
    "dup_id": TWO + rel(1, "x", 2, 3) + rel(2, "y", 1, 3),
    "dup_triple": TWO + rel(1, "x", 2, 1) + rel(1, "x", 2, 2),
    "self": TWO + rel(1, "x", 1, 1),
    "missing_box": TWO + rel(1, "x", 7, 1),
    "empty_predicate": TWO + rel(1, " ", 2, 1),
    "self_then_bad_id": TWO + rel(1, "x", 1, 1) + rel("q", "x", 2, 2),
    "bad_id": TWO + rel(1, "x", 2, "q"),
    "huge_id": TWO + rel(1, "x", 2, 2**31),
    "old_spelling": obj(3, "a") + obj(9, "b", 40) + rel(3, "on", 9, None, ("subject", "object")),
    "dup_box": obj(1, "a") + obj(1, "b", 40),
    "outside": obj(1, "a", 300),
}


def doc(body: str) -> bytes:
    return (f"<annotation><filename>f.png</filename><size><width>200</width><height>100</height>"
            f"</size>{body}</annotation>").encode()


def reading(fn, data):
    try:
        return fn(data)
    except AnnotationFileError as exc:
        return ("refused", str(exc))


def full(data):
    ann = parse_voc(data, "f.xml")
    return ann.boxes, [r.key for r in ann.relations.values()]


def light(data):
    ann, triples = parse_voc_light(data, "f.xml")
    return ann.boxes, triples


@pytest.mark.parametrize("name", sorted(CASES))
def test_light_reading_equals_parse_voc(name):
    data = doc(CASES[name])
    assert reading(light, data) == reading(full, data)


@pytest.mark.parametrize("name", sorted(voc_family(random.Random(0))))
def test_light_reading_equals_parse_voc_on_the_fuzz_corpus(name):
    data = voc_family(random.Random(0))[name]
    if isinstance(data, str):
        data = data.encode()
    assert reading(light, data) == reading(full, data)


def test_awkward_labels_round_trip_through_the_export(tmp_path):
    folder = tmp_path / "img"
    labels = ['caf\u00e9 \u2615', "{0} {}", "100% %d %s", 'quote " \\ back', "\u65e5\u672c"]
    body = "".join(obj(i + 1, lab.replace("&", "&amp;").replace('"', "&quot;"), 5 + 30 * i)
                   for i, lab in enumerate(labels[:4])) + rel(1, "{1} 50%", 2, 1)
    make_image(folder / "f.png", (200, 100))
    (folder / "f.xml").write_bytes(doc(body + obj(5, labels[4], 160)))
    export_vg(Dataset(folder), str(tmp_path / "vg"), LabelSet())
    graph = json.loads((tmp_path / "vg" / "scene_graphs.json").read_text(encoding="utf-8"))[0]
    assert [o["names"][0] for o in graph["objects"]] == labels
    assert [o["object_id"] for o in graph["objects"]] == [1, 2, 3, 4, 5]
    assert graph["relationships"] == [{"relationship_id": 1, "predicate": "{1} 50%",
                                       "synsets": [], "subject_id": 1, "object_id": 2}]
    rels = json.loads((tmp_path / "vg" / "relationships.json").read_text(encoding="utf-8"))
    assert rels[0]["relationships"][0]["subject"]["name"] == labels[0]
