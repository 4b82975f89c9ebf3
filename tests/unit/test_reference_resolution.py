"""Reference files that name boxes by label, with a label on two or three boxes: the layout
picks the box pairs the annotator meant, and no contradiction is ever added.

``duplicated_set`` is the measured test set: 20 frames of 4 boxes (80 boxes), every ordered pair
related by its geometric predicate (240 relations); 10 frames repeat a label (7 twice, 3 three
times). The old last-box rule is measured beside it (``geometry=False``).
"""

from __future__ import annotations

import itertools
import json
import random

import pytest

from labelimg_rel import label_resolution
from labelimg_rel.cli import main
from labelimg_rel.formats.reference import (
    is_resolved_flag,
    parse_reference,
    read_reference_single,
    to_reference,
)
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from labelimg_rel.review import flag_counts, review
from labelimg_rel.spatial import predicate_matrix
from tests.conftest import make_image

W, H = 640, 480
LABELS = ("red container", "orange container", "yellow container", "robot manipulator")
CONFLICTS = ("contradiction", "inverse_conflict")


def frame(rng: random.Random, labels: list[str], keep: float = 1.0) -> ImageAnnotation:
    """Boxes at random places, each ordered pair related by its layout (with probability
    ``keep``): what an annotator following the geometry draws."""
    ann = ImageAnnotation(filename="f.png", width=W, height=H)
    for label in labels:
        x, y = rng.uniform(40, W - 40), rng.uniform(40, H - 40)
        ann.add_box(label, (x - 20, y - 15, x + 20, y + 15))
    ids = list(ann.boxes)
    mat = predicate_matrix(list(ann.boxes.values()))
    for i, s in enumerate(ids):
        for j, o in enumerate(ids):
            if i != j and mat[i, j] and rng.random() < keep:
                ann.add_relation(s, mat[i, j], o)
    return ann


def duplicated_set(seed: int = 11, keep: float = 1.0) -> list[ImageAnnotation]:
    rng = random.Random(seed)
    out = []
    for k in range(20):
        labels = list(LABELS)
        if k < 7:  # two boxes with one label
            i, j = rng.sample(range(3), 2)
            labels[j] = labels[i]
        elif k < 10:  # three boxes with one label
            labels[:3] = [labels[rng.randrange(3)]] * 3
        rng.shuffle(labels)
        out.append(frame(rng, labels, keep))
    return out


def read_back(truth: ImageAnnotation, geometry: bool = True) -> ImageAnnotation:
    data = json.dumps(to_reference([truth])).encode()
    [ann] = parse_reference(data, "f.json", lambda _name: (W, H), geometry=geometry)
    return ann


def conflicts(ann: ImageAnnotation) -> int:
    return sum(i.kind in CONFLICTS for i in review(ann, load_label_set()))


def measure(truths: list[ImageAnnotation], geometry: bool) -> dict[str, int]:
    """Relations, how many land on a pair the annotator did not mean, and the flags."""
    total = wrong = same_label_wrong = added = resolved_wrong = 0
    anns = []
    for truth in truths:
        ann = read_back(truth, geometry)
        anns.append(ann)
        meant = {r.key for r in truth.relations.values()}
        total += len(truth.relations)
        for rel in ann.relations.values():
            if rel.key not in meant:
                wrong += 1
                same = ann.boxes[rel.subject_id].label == ann.boxes[rel.object_id].label
                same_label_wrong += same
                resolved_wrong += is_resolved_flag(rel.flag)
        wrong += len(ann.unresolved)
        added += conflicts(ann) - conflicts(truth)
    counts = flag_counts(anns)
    return {"relations": total, "wrong": wrong, "same_label_wrong": same_label_wrong,
            "resolved": counts.resolved, "ambiguous": counts.ambiguous,
            "unresolved": counts.unresolved, "contradictions_added": added,
            "resolved_wrong": resolved_wrong,
            "involving_repeated": sum(
                1 for t in truths for r in t.relations.values()
                if any(sum(b.label == t.boxes[e].label for b in t.boxes.values()) > 1
                       for e in (r.subject_id, r.object_id)))}


def test_the_measured_set_reads_back_whole_with_its_repeated_labels_flagged():
    """The measured set through the reference writer and reader: its 80 boxes and 240
    relations all come back, none contradicting another, and exactly the 10 frames that repeat
    a label (7 twice, 3 three times) carry resolution flags."""
    truths = duplicated_set()
    anns = [read_back(t) for t in truths]
    assert sum(len(a.boxes) for a in anns) == 80
    assert sum(len(a.relations) for a in anns) == 240 and not any(a.unresolved for a in anns)
    assert all(conflicts(a) == 0 for a in anns)
    flagged = [k for k, a in enumerate(anns)
               if any(is_resolved_flag(r.flag) for r in a.relations.values())]
    assert flagged == list(range(10))
    repeats = [4 - len({b.label for b in a.boxes.values()}) for a in anns[:10]]
    assert repeats == [1] * 7 + [2] * 3


def test_geometry_picks_the_intended_boxes_on_the_fully_related_set():
    old = measure(duplicated_set(), geometry=False)
    new = measure(duplicated_set(), geometry=True)
    assert old["wrong"] > 30 and old["same_label_wrong"] > 0  # the reported defect
    assert old["contradictions_added"] > 0
    assert new["wrong"] == 0 and new["contradictions_added"] == 0
    assert new["resolved"] == new["involving_repeated"] and new["ambiguous"] == 0


def test_partially_related_frames_stay_flagged_where_the_layout_cannot_tell():
    for seed in range(5):
        truths = duplicated_set(seed, keep=0.6)
        old, new = measure(truths, geometry=False), measure(truths, geometry=True)
        assert new["contradictions_added"] == 0
        assert new["resolved_wrong"] == 0  # "resolved" is never a wrong pair
        assert new["wrong"] <= old["wrong"]
        assert new["resolved"] + new["ambiguous"] == old["ambiguous"]


def ref_entry(boxes, triples):
    return [{"image": "f.png", "annotations": [
        {"label": lab, "coordinates": {"x": x, "y": y, "width": 20, "height": 20}}
        for lab, x, y in boxes], "predicates": [
        {"ID": str(i), "subject_label": s, "object_label": o, "predicate": p}
        for i, (s, p, o) in enumerate(triples, 1)]}]


def parse(doc, geometry=True):
    [ann] = parse_reference(json.dumps(doc).encode(), "f.json", lambda _n: (W, H),
                               geometry=geometry)
    return ann


def test_same_label_pair_gets_both_ordered_pairs_not_one_twice():
    doc = ref_entry([("red", 100, 100), ("red", 300, 100)],
                    [("red", "right of", "red"), ("red", "left of", "red")])
    old, new = parse(doc, geometry=False), parse(doc)
    assert {r.key for r in old.relations.values()} == {(2, "right of", 1), (2, "left of", 1)}
    assert conflicts(old) == 1  # "red left of red" and "red right of red" on #2 -> #1
    assert {r.key for r in new.relations.values()} == {(2, "right of", 1), (1, "left of", 2)}
    assert conflicts(new) == 0
    assert all(r.flag == "resolved by geometry: 2 boxes labelled 'red'; geometry agrees with "
               "1 of 2 candidates" for r in new.relations.values())


def test_three_of_a_label_in_a_row():
    reds = [("red", x, 200) for x in (100, 300, 500)]
    triples = [("red", "left of", "red")] * 3 + [("red", "right of", "red")] * 3 + \
        [("cup", "below", "red")] * 3
    new = parse(ref_entry(reds + [("cup", 300, 450)], triples))
    keys = {r.key for r in new.relations.values()}
    assert keys == {(1, "left of", 2), (1, "left of", 3), (2, "left of", 3),
                    (2, "right of", 1), (3, "right of", 1), (3, "right of", 2),
                    (4, "below", 1), (4, "below", 2), (4, "below", 3)}
    assert conflicts(new) == 0 and not new.unresolved
    assert flag_counts([new]).resolved == 9
    # Cup on the diagonal of the outer reds (|dx| == |dy|: "right of"/"left of" by the rule):
    # the duplicate rule still places all three "below", but those two are left ambiguous.
    new = parse(ref_entry(reds + [("cup", 300, 400)], triples))
    assert {r.key for r in new.relations.values()} == keys
    assert flag_counts([new]).summary() == \
        "7 resolved by geometry, 2 still ambiguous, 0 unresolved"


def test_when_the_layout_fits_several_pairs_the_relation_stays_ambiguous():
    doc = ref_entry([("red", 100, 100), ("red", 100, 300), ("robot", 500, 200)],
                    [("robot", "right of", "red")])
    [rel] = parse(doc).relations.values()
    assert rel.key == (3, "right of", 2)  # the last red, as before
    assert rel.flag == ("ambiguous: 2 boxes labelled 'red'; geometry agrees with 2 of 2 "
                        "candidates; resolved to #3 -> #2")


def test_a_predicate_without_geometry_keeps_the_last_box_rule():
    doc = ref_entry([("red", 100, 100), ("red", 300, 100), ("robot", 200, 300)],
                    [("robot", "holds", "red"), ("robot", "holds", "red")])
    rels = list(parse(doc).relations.values())
    assert [r.key for r in rels] == [(3, "holds", 2), (3, "holds", 1)]
    assert all("ambiguous" in r.flag and "no geometric meaning" in r.flag for r in rels)


def test_a_contradiction_the_file_implies_is_kept_and_none_is_added():
    # Two reds, "red left of red" twice: one of the two ordered pairs must say the wrong thing.
    doc = ref_entry([("red", 100, 100), ("red", 300, 100)],
                    [("red", "left of", "red"), ("red", "left of", "red"),
                     ("red", "left of", "red")])
    ann = parse(doc)
    assert conflicts(ann) == 1 and len(ann.relations) == 2 and len(ann.unresolved) == 1
    good = ann.find_relation(1, "left of", 2)
    bad = ann.find_relation(2, "left of", 1)
    assert is_resolved_flag(good.flag) and bad.flag.startswith("ambiguous")


def _min_conflicts(doc) -> int:
    """Brute force: the fewest contradictions any placement of the relations can have."""
    base = parse(doc, geometry=False)
    for rel in list(base.relations.values()):
        base.remove_relation(rel.id)
    base.unresolved.clear()
    by_label: dict[str, list[int]] = {}
    for b in base.boxes.values():
        by_label.setdefault(b.label, []).append(b.id)
    triples = [(p["subject_label"], p["predicate"], p["object_label"])
               for p in doc[0]["predicates"]]
    options = [[(s, o) for s in by_label.get(sl, []) for o in by_label.get(ol, []) if s != o]
               + [None] for sl, _p, ol in triples]
    best = None
    for combo in itertools.product(*options):
        ann = base.copy()
        ok = 0
        for (_sl, p, _ol), pair in zip(triples, combo, strict=True):
            if pair is not None and ann.find_relation(pair[0], p, pair[1]) is None:
                ann.add_relation(pair[0], p, pair[1])
                ok += 1
        key = (-ok, conflicts(ann))
        best = key if best is None or key < best else best
    return best[1]


def test_random_files_never_get_more_contradictions_than_they_must():
    rng = random.Random(5)
    for _ in range(60):
        labels = [rng.choice(("red", "red", "cup")) for _ in range(rng.randint(2, 3))]
        boxes = [(lab, rng.uniform(30, W - 30), rng.uniform(30, H - 30)) for lab in labels]
        triples = [(rng.choice(labels), rng.choice(("left of", "right of", "above", "below")),
                    rng.choice(labels)) for _ in range(rng.randint(1, 4))]
        doc = ref_entry(boxes, triples)
        new, old = parse(doc), parse(doc, geometry=False)
        assert len(new.relations) == len(old.relations)
        assert conflicts(new) == _min_conflicts(doc) <= conflicts(old)


def test_large_groups_fall_back_without_hanging(monkeypatch):
    monkeypatch.setattr(label_resolution, "SEARCH_STEPS", 300)
    rng = random.Random(2)
    truth = frame(rng, ["red"] * 8, keep=0.5)
    ann = read_back(truth)
    assert len(ann.relations) + len(ann.unresolved) == len(truth.relations)
    assert conflicts(ann) == 0
    monkeypatch.setattr(label_resolution, "SEARCH_CELLS", 10)
    ann = read_back(truth)
    assert all("too many candidates" in r.flag for r in ann.relations.values())


def test_only_the_used_entry_needs_its_image(tmp_path):
    make_image(tmp_path / "f.png", (W, H))
    doc = ref_entry([("cup", 100, 100)], []) + [dict(ref_entry([("cup", 5, 5)], [])[0],
                                                     image="gone.png")]
    (tmp_path / "f.json").write_text(json.dumps(doc[::-1]))
    ann = read_reference_single(tmp_path / "f.json")
    assert ann.filename == "f.png" and ann.boxes[1].rect == (90, 90, 110, 110)


@pytest.fixture
def ref_folder(tmp_path):
    images = tmp_path / "images"
    for k, truth in enumerate(duplicated_set()):
        truth.filename = f"f{k:02d}.png"
        make_image(images / truth.filename, (W, H))
        (images / f"f{k:02d}.json").write_text(json.dumps(to_reference([truth])))
    return images


def test_convert_and_check_report_resolved_and_ambiguous(ref_folder, tmp_path, capsys):
    assert main(["convert", str(ref_folder), "--to", "voc", "-o", str(tmp_path / "v")]) == 0
    out = capsys.readouterr().out
    assert "converted 20 file(s)" in out
    assert "(106 resolved by geometry, 0 still ambiguous, 0 unresolved)" in out
    assert "flagged " in out and ": resolved: relation #" in out
    assert main(["check", str(ref_folder), "--geometry"]) == 1
    out = capsys.readouterr().out
    assert "relations named by label: 106 resolved by geometry, 0 still ambiguous, " \
           "0 unresolved" in out
    assert ": geometry:" not in out and "contradiction" not in out
    assert main(["check", str(ref_folder), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["relations_from_labels"] == {"resolved": 106, "ambiguous": 0, "unresolved": 0}


def test_many_identical_relations_neither_recurse_nor_hang():
    doc = ref_entry([("red", 100, 100), ("red", 300, 100)], [("red", "left of", "red")] * 1000)
    ann = parse(doc)
    assert len(ann.relations) == 2 and len(ann.unresolved) == 998
