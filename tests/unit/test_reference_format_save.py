"""Saving in the reference tool's format: only ``<stem>.json`` is written, other images' entries
in that file are kept, an XML that would hide it is refused, and losses are said once."""

import json
import os

import pytest

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import RefusedError


def reader_view(path, image):
    """What the reference tool's CreateML reader takes from a file for one image: shapes as
    (label, corner points from centre +- half size) and (subject, object, predicate) triples."""
    shapes, triples = [], []
    for entry in json.loads(open(path).read()):
        if entry["image"] == image:
            for a in entry["annotations"]:
                c = a["coordinates"]
                shapes.append((a["label"], (c["x"] - c["width"] / 2, c["y"] - c["height"] / 2,
                                            c["x"] + c["width"] / 2, c["y"] + c["height"] / 2)))
            triples += [(p["subject_label"], p["object_label"], p["predicate"])
                        for p in entry["predicates"]]
    return shapes, triples


@pytest.fixture
def ref(demo_data):
    ds = Dataset(demo_data["images"], demo_data["labels"], save_format="reference")
    name = next(n for n in ds.images if (ds.annotation_path(n) or "").endswith(".json"))
    return ds, name, ds.annotation_path(name)


def test_round_trip_keeps_the_reference_readers_view(ref):
    ds, name, path = ref
    before = reader_view(path, name)
    ann, source = ds.load(name)
    assert source == path
    ds.save(name, ann)
    assert reader_view(path, name) == before
    assert not os.path.exists(path[:-5] + ".xml")


def test_other_images_in_the_same_file_are_kept(ref):
    ds, name, path = ref
    entries = json.loads(open(path).read())
    other = dict(entries[0], image=next(n for n in ds.images if n != name))
    with open(path, "w") as fh:
        json.dump([other] + entries, fh)
    ann, _ = ds.load(name)
    ann.remove_relation(next(iter(ann.relations)))
    ds.save(name, ann)
    saved = json.loads(open(path).read())
    assert saved[0] == other and len(saved) == 2
    assert len(saved[1]["predicates"]) == len(entries[0]["predicates"]) - 1


def test_an_xml_that_would_hide_the_json_is_refused(ref):
    ds, name, path = ref
    xml = path[:-5] + ".xml"
    open(xml, "w").write("<annotation/>")
    before = open(path, "rb").read()
    ann, _ = ds.load(name)
    with pytest.raises(RefusedError, match="would hide the reference JSON"):
        ds.save(name, ann)
    assert open(path, "rb").read() == before


def test_losses_are_reported_once_per_image(ref):
    ds, name, _path = ref
    ann, _ = ds.load(name)
    ann.add_box(ann.boxes[1].label, (1, 1, 20, 20))
    ann.add_relation(5, "left of", 2)
    ann.verified = True
    losses = ds.new_warnings(name, ann)
    assert any("2 boxes are labelled" in w for w in losses)
    assert any("verified" in w for w in losses)
    assert ds.new_warnings(name, ann) == []


def test_suggest_write_in_reference_format_writes_only_json(demo_data, capsys):
    labels = demo_data["labels"]
    xml_before = {n: open(os.path.join(labels, n), "rb").read() for n in os.listdir(labels)
                  if n.endswith(".xml")}
    assert main(["suggest", demo_data["images"], "--save-dir", labels, "--write",
                 "--format", "reference"]) in (0, 1)
    assert {n: open(os.path.join(labels, n), "rb").read() for n in os.listdir(labels)
            if n.endswith(".xml")} == xml_before
    out = capsys.readouterr().out
    assert "would hide the reference JSON" in out  # the VOC-labelled frames are refused
