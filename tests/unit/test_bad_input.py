"""Every kind of bad annotation file raises AnnotationFileError naming the path; nothing changes."""

import json
import os

import pytest

from labelimg_rel.dataset import load_annotation
from labelimg_rel.errors import AnnotationFileError
from tests.conftest import make_image

SIZE = "<size><width>640</width><height>480</height><depth>3</depth></size>"


def voc(objects: str = "", size: str = SIZE, extra: str = "") -> bytes:
    return f"<annotation><filename>a.jpg</filename>{size}{objects}{extra}</annotation>".encode()


def obj(box="10 10 50 50", name="cup", oid=""):
    x1, y1, x2, y2 = box.split()
    ident = f"<id>{oid}</id>" if oid else ""
    return (f"<object>{ident}<name>{name}</name><bndbox><xmin>{x1}</xmin><ymin>{y1}</ymin>"
            f"<xmax>{x2}</xmax><ymax>{y2}</ymax></bndbox></object>")


XXE = b"""<?xml version="1.0"?>
<!DOCTYPE annotation [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<annotation><filename>&secret;</filename>""" + SIZE.encode() + b"</annotation>"

LAUGHS = b"""<?xml version="1.0"?>
<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;&lol;&lol;&lol;&lol;">
<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;&lol2;">]>
<annotation><filename>&lol3;</filename>""" + SIZE.encode() + b"</annotation>"

BAD_XML = {
    "truncated": (voc(obj())[:-20], "well-formed"),
    "external entity": (XXE, "entities"),
    "billion laughs": (LAUGHS, "entities"),
    "non utf-8": (voc(obj(name="caf\xe9")).replace(b"caf\xc3\xa9", b"caf\xe9"), "well-formed"),
    "missing size": (voc(obj(), size=""), "size"),
    "inverted box": (voc(obj("50 10 10 50")), "inverted"),
    "box outside image": (voc(obj("10 10 700 50")), "outside"),
    "non numeric": (voc(obj("a 10 50 50")), "not a number"),
    "nan": (voc(obj("nan 10 50 50")), "not finite"),
    "duplicate ids": (voc(obj(oid="1") + obj(oid="1")), "duplicate object id"),
    "dangling relation": (voc(obj(oid="1") + obj(oid="2"), extra=(
        "<relation><id>1</id><subject>1</subject><predicate>left of</predicate>"
        "<object>7</object></relation>")), "missing box id 7"),
    "empty": (b"", "empty"),
    "wrong root": (b"<html/>", "expected <annotation>"),
}


@pytest.mark.parametrize("name", sorted(BAD_XML))
def test_bad_voc_files_raise_our_error_and_stay_unchanged(tmp_path, name):
    data, reason = BAD_XML[name]
    path = tmp_path / "a.xml"
    path.write_bytes(data)
    with pytest.raises(AnnotationFileError, match=reason) as info:
        load_annotation(path)
    assert info.value.path == str(path)
    assert path.read_bytes() == data


BAD_JSON = {
    "not a list": (json.dumps({"image": "a.jpg"}), "expected a JSON list"),
    "empty": ("", "empty"),
    "garbage": ("[{", "not valid JSON"),
    "nan coordinate": (json.dumps([{"image": "a.jpg", "annotations": [{"label": "cup",
                       "coordinates": {"x": "nan", "y": 1, "width": 2, "height": 2}}]}]),
                       "not finite"),
    "only another image's entry": (json.dumps([{"image": "nothere.jpg", "annotations": []}]),
                                   "holds no entry for 'a.\\*'.*'nothere.jpg'"),
}


@pytest.mark.parametrize("name", sorted(BAD_JSON))
def test_bad_reference_files_raise_our_error(tmp_path, name):
    make_image(tmp_path / "a.jpg")
    text, reason = BAD_JSON[name]
    path = tmp_path / "a.json"
    path.write_text(text)
    with pytest.raises(AnnotationFileError, match=reason):
        load_annotation(path, [str(tmp_path)])
    assert path.read_text() == text


def test_a_directory_where_a_file_is_expected(tmp_path):
    os.mkdir(tmp_path / "a.xml")
    with pytest.raises(AnnotationFileError, match="is a directory"):
        load_annotation(tmp_path / "a.xml")


def test_external_entity_is_never_read(tmp_path):
    secret = tmp_path / "secret.txt"
    secret.write_text("TOPSECRET")
    path = tmp_path / "a.xml"
    path.write_bytes(XXE.replace(b"file:///etc/passwd", secret.as_uri().encode()))
    with pytest.raises(AnnotationFileError) as info:
        load_annotation(path)
    assert "TOPSECRET" not in str(info.value)
