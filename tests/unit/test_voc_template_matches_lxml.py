"""The save path's VOC template writes exactly the bytes lxml's builder writes, on randomised
annotations (odd labels, escapes, robot positions, flags, unresolved relations); what it
cannot write plainly (kept foreign XML, control characters) it leaves to the builder."""

from __future__ import annotations

import random

import pytest

from labelimg_rel.formats.voc import built_voc_bytes, parse_voc, to_voc_bytes
from labelimg_rel.formats.voc_template import template_bytes
from labelimg_rel.model import ImageAnnotation, RobotPosition, UnresolvedRelation

PIECES = ["cup", "red container", "a&b", "<x>", 'say "hi"', "it's", "ä ü 漢字", "🙂", " pad ",
          "", "x>y", "&amp;", "\u00a0nbsp", "\u2028sep", "]]>", "\U0010fffd"]
ODD = ["tab\there", "cr\rlf\n", "\x85nel", "\x01ctl", "\ufffe", "\x7f"]  # left to lxml


def _text(rng: random.Random) -> str:
    return "".join(rng.choice(ODD if rng.random() < 0.01 else PIECES)
                   for _ in range(rng.randint(0, 3)))


def annotation(rng: random.Random) -> ImageAnnotation:
    ann = ImageAnnotation(filename=_text(rng) + ".png", width=rng.randint(600, 4000),
                          height=rng.randint(600, 4000), depth=rng.choice([1, 3, 4]),
                          folder=_text(rng), path=_text(rng), verified=rng.random() < 0.5,
                          segmented=rng.choice(["0", "1"]))
    if rng.random() < 0.5:
        ann.robot_position = RobotPosition(
            rng.uniform(-2, 2), rng.choice([0.0, -0.0, 1e-300, 123456.789]), rng.uniform(-1, 1),
            frame=rng.choice([None, "", "base_link", _text(rng)]),
            stamp_ns=rng.choice([None, 0, 1650000000003000000]),
            dt_ms=rng.choice([None, 3.0, 0.0004, -12.3456]))
    for _ in range(rng.randint(0, 8)):
        x, y = rng.randint(0, 500), rng.randint(0, 500)
        box = ann.add_box(_text(rng) or "box", (x, y, x + rng.randint(1, 90), y + 9))
        box.pose = rng.choice(["Unspecified", "Left", _text(rng)])
        box.truncated, box.difficult = rng.random() < 0.3, rng.random() < 0.3
        if rng.random() < 0.05:
            box.extra_xml.append("<occluded>1</occluded>")
    ids = list(ann.boxes)
    for _ in range(rng.randint(0, 12) if len(ids) > 1 else 0):
        s, o = rng.sample(ids, 2)
        pred = rng.choice(["left of", "on", _text(rng) or "near"])
        if ann.find_relation(s, pred, o) is None:
            rel = ann.add_relation(s, pred, o)
            if rng.random() < 0.2:
                rel.flag = rng.choice(["ambiguous: 2 boxes labelled 'cup'", _text(rng)])
    for _ in range(rng.choice([0, 0, 1, 2])):
        ann.unresolved.append(UnresolvedRelation(_text(rng), "on", _text(rng), _text(rng)))
    if rng.random() < 0.05:
        ann.extra_xml.append("<owner>lab</owner>")
    return ann


def built_or_refused(ann: ImageAnnotation) -> bytes | None:
    try:
        return built_voc_bytes(ann)
    except ValueError:
        return None


def test_the_template_writes_the_builders_bytes_on_random_annotations():
    rng = random.Random(2026_12_21)
    plain = 0
    for _ in range(3000):
        ann = annotation(rng)
        fast = template_bytes(ann)
        if fast is None:
            continue
        plain += 1
        assert fast == built_or_refused(ann), ann
    assert 1000 < plain < 3000  # both paths were taken


def test_what_the_template_leaves_is_written_by_the_builder():
    ann = ImageAnnotation(filename="a.png", width=10, height=10)
    ann.add_box("cup\x01", (1, 1, 5, 5))
    assert template_bytes(ann) is None
    with pytest.raises(ValueError):
        to_voc_bytes(ann)  # lxml refuses the control character, as before
    ann.boxes[1].label = "cup"
    ann.boxes[1].extra_xml.append("<occluded>1</occluded>")
    assert template_bytes(ann) is None
    assert b"<occluded>1</occluded>" in to_voc_bytes(ann)


def test_a_template_file_reads_back_as_written():
    ann = ImageAnnotation(filename="a&b.png", width=640, height=480, verified=True)
    ann.add_box("red <container>", (5, 6, 50, 60))
    ann.add_box('"cup"', (70, 6, 90, 60))
    ann.add_relation(1, "left of", 2).flag = "ambiguous: 2 boxes"
    assert template_bytes(ann) is not None
    back = parse_voc(to_voc_bytes(ann))
    assert [(b.label, b.rect) for b in back.boxes.values()] == \
        [("red <container>", (5, 6, 50, 60)), ('"cup"', (70, 6, 90, 60))]
    assert [(r.key, r.flag) for r in back.relations.values()] == \
        [((1, "left of", 2), "ambiguous: 2 boxes")]
    assert back.verified and back.filename == "a&b.png"
