"""eval's lean label reading (``eval_labels.load_eval_batch``) gives, for every file, exactly
what the export's reading (``load_batch(vg=True)``) gives of the fields scoring uses: the same
labels (unknown ones kept), boxes in the same order, the same relations resolved to the same
box indices, the same verdict (the same reason for a refused file) and the same notes. Checked
on the fuzz corpus (VOC and reference JSON, links, FIFOs), on writer files and their mutants,
LabelImg files, a reference-format folder and a LabelImg YOLO folder."""

import random

from fuzz_corpus import build, mutate, png_bytes
from lxml import etree

from labelimg_rel.dataset import Dataset, load_batch
from labelimg_rel.eval_labels import annotation_record, eval_record, load_eval_batch
from labelimg_rel.formats.reference import write_reference
from labelimg_rel.formats.vg import VGRecord
from labelimg_rel.formats.voc import to_voc_bytes, write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.sgg_eval_core import EvalRecord

LABELS = ["cup", "bowl", "caf\u00e9 \u2615", "robot manipulator", "never heard of it"]
PREDICATES = ["left of", "on", "frobnicates", "\u4e0a"]


def full(dataset, names):
    return [(eval_record(r) if isinstance(r, VGRecord) else r, e, n)
            for r, e, n in load_batch(names, vg=True, dataset=dataset)]


def assert_same(dataset) -> int:
    """The two readings of every image agree; returns how many frames had relations."""
    names = list(dataset.images)
    lean, want = load_eval_batch(names, dataset), full(dataset, names)
    for name, got, expected in zip(names, lean, want, strict=True):
        assert got == expected, name
        assert got[0] is None or isinstance(got[0], EvalRecord)
    return sum(bool(r and r.pairs) for r, _e, _n in lean)


def annotation(rng: random.Random, name: str) -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=64, height=48)
    for _ in range(rng.randrange(0, 6)):
        x, y = rng.randrange(0, 40), rng.randrange(0, 30)
        ann.add_box(rng.choice(LABELS), (x, y, x + rng.randrange(1, 20), y + rng.randrange(1, 15)))
    ids = list(ann.boxes)
    for _ in range(rng.randrange(0, 8) if len(ids) > 1 else 0):
        s, o = rng.sample(ids, 2)
        p = rng.choice(PREDICATES)
        if ann.find_relation(s, p, o) is None:
            ann.add_relation(s, p, o)
    return ann


def element_mutant(rng: random.Random, data: bytes) -> bytes:
    """One element-level change: a value, a removed or repeated element, ids dropped."""
    root = etree.fromstring(data)
    elements = list(root.iter())
    el = rng.choice(elements)
    op = rng.randrange(5)
    if op == 0:
        el.text = rng.choice(["", " 3 ", "-1", "1e1", "nan", "10.5", "abc", "2", "on"])
    elif op == 1 and el is not root:
        el.getparent().remove(el)
    elif op == 2 and el is not root:
        el.addnext(etree.fromstring(etree.tostring(el)))
    elif op == 3:
        for obj_id in root.iterfind("object/id"):
            obj_id.getparent().remove(obj_id)  # LabelImg's layout: ids 1..n
    else:
        root.append(etree.fromstring("<relation><id>99</id><subject_id>1</subject_id>"
                                     "<predicate>on</predicate><object_id>2</object_id>"
                                     "</relation>"))
    return etree.tostring(root)


def test_the_lean_reading_is_the_exports_on_the_fuzz_corpus(tmp_path):
    corpus = build(tmp_path / "corpus")
    assert_same(Dataset(str(corpus.images)))
    assert_same(Dataset(str(corpus.images), save_format="reference"))
    assert_same(Dataset(str(corpus.fifos)))


def test_the_lean_reading_is_the_exports_on_writer_files_and_their_mutants(tmp_path):
    rng = random.Random(25)
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(400):
        name = f"{i:04d}.png"
        (folder / name).write_bytes(b"")  # listed by name; the reading never opens it
        data = to_voc_bytes(annotation(rng, name))
        kind = i % 4
        if kind == 1:
            data = element_mutant(rng, data)
        elif kind == 2:
            data = mutate(rng, data, 1)[0]
        (folder / f"{i:04d}.xml").write_bytes(data)
    assert assert_same(Dataset(str(folder))) > 100


def test_the_lean_reading_is_the_exports_in_reference_and_yolo_folders(tmp_path):
    rng = random.Random(7)
    ref, yolo = tmp_path / "ref", tmp_path / "yolo"
    ref.mkdir()
    yolo.mkdir()
    (yolo / "classes.txt").write_text("cup\nbowl\n")
    image = png_bytes((64, 48))  # both formats take the frame's size from its image
    for i in range(40):
        name = f"{i:03d}.png"
        ann = annotation(rng, name)
        for folder in (ref, yolo):
            (folder / name).write_bytes(image)
        write_reference([ann], str(ref / f"{i:03d}.json"))
        if i % 3 == 0:
            write_voc(ann, str(ref / f"{i:03d}.xml"))  # the JSON is read first there
        (yolo / f"{i:03d}.txt").write_text(
            "".join(f"{rng.randrange(2)} 0.5 0.5 0.25 0.25\n" for _ in range(i % 4)))
    assert assert_same(Dataset(str(ref), save_format="reference")) > 10
    assert_same(Dataset(str(ref)))
    assert_same(Dataset(str(yolo)))


def test_scoring_the_lean_records_gives_the_figures_of_the_annotations():
    """All frames' records are turned into arrays at once; the figures and every frame's
    ranks are those of the annotations one by one (unknown labels and predicates too)."""
    import numpy as np
    from test_eval_matches_sgb_definitions import PREDICATES as PREDS
    from test_eval_matches_sgb_definitions import as_inputs, random_case

    from labelimg_rel.sgg_eval import evaluate

    rng = random.Random(2512)
    for mode in ("sgdet", "sgcls", "predcls"):
        frames, preds = as_inputs([random_case(rng, mode) for _ in range(40)])
        for _name, ann in frames[::3]:
            for box in list(ann.boxes.values())[:1]:
                box.label = "a label no one declared"
            for rel in list(ann.relations.values())[:1]:
                rel.predicate = "a predicate no one declared"
        records = [(name, annotation_record(ann)) for name, ann in frames]
        want = evaluate(frames, preds, PREDS, mode)
        got = evaluate(records, preds, PREDS, mode)
        assert got.to_json() == want.to_json()
        for a, b in zip(want.results, got.results, strict=True):
            assert a.name == b.name and np.array_equal(a.predicates, b.predicates)
            assert all(np.array_equal(a.ranks[k], b.ranks[k]) for k in ("gc", "nogc"))
