"""Reference LabelImg-Rel JSON: label resolution, flags, image sizes, round trip through VOC."""

import json

from labelimg_rel.formats.reference import read_reference_single, write_reference
from labelimg_rel.formats.voc import read_voc, write_voc
from tests.conftest import make_image


def box(label, x, y, w=20, h=20):
    return {"label": label, "coordinates": {"x": x, "y": y, "width": w, "height": h}}


def rel(i, s, p, o):
    return {"ID": str(i), "subject_label": s, "object_label": o, "predicate": p}


def write_ref(tmp_path, annotations, predicates, size=(320, 240)):
    make_image(tmp_path / "f.jpg", size)
    path = tmp_path / "f.json"
    path.write_text(json.dumps([{"image": "f.jpg", "annotations": annotations,
                                 "predicates": predicates}]))
    return path


def test_centres_become_corners_and_size_comes_from_the_image(tmp_path):
    path = write_ref(tmp_path, [box("cup", 50, 60, 20, 10)], [], size=(320, 240))
    ann = read_reference_single(path)
    assert (ann.width, ann.height) == (320, 240)
    assert ann.boxes[1].rect == (40, 55, 60, 65)


def test_unique_labels_resolve_without_flags(tmp_path):
    path = write_ref(tmp_path, [box("cup", 50, 50), box("robot manipulator", 150, 50)],
                     [rel(1, "cup", "left of", "robot manipulator")])
    ann = read_reference_single(path)
    assert ann.relations[1].key == (1, "left of", 2) and ann.relations[1].flag is None


def test_repeated_label_resolves_to_last_box_and_is_flagged(tmp_path):
    path = write_ref(tmp_path, [box("cup", 50, 50), box("cup", 250, 50), box("robot", 150, 150)],
                     [rel(1, "robot", "below", "cup"), rel(2, "robot", "below", "cup")])
    ann = read_reference_single(path)
    first, second = ann.relations[1], ann.relations[2]
    assert first.key == (3, "below", 2)  # the last 'cup', as the reference tool resolved it
    assert second.key == (3, "below", 1)  # next candidate, not a silent duplicate
    assert "ambiguous" in first.flag and "2 boxes labelled 'cup'" in first.flag
    assert read_reference_single(path).relations == ann.relations  # deterministic


def test_relation_to_missing_label_is_kept_as_unresolved(tmp_path):
    path = write_ref(tmp_path, [box("cup", 50, 50)], [rel(1, "cup", "left of", "spoon")])
    ann = read_reference_single(path)
    assert ann.relations == {}
    [un] = ann.unresolved
    assert (un.subject_label, un.predicate, un.object_label) == ("cup", "left of", "spoon")
    assert "spoon" in un.reason


def test_reference_to_voc_to_reference_keeps_boxes_and_relations(tmp_path, two_cups):
    make_image(tmp_path / "a.jpg")
    write_reference([two_cups], tmp_path / "a.json")
    first = read_reference_single(tmp_path / "a.json")
    write_voc(first, tmp_path / "a.xml")
    write_reference([read_voc(tmp_path / "a.xml")], tmp_path / "out" / "a.json")
    assert (json.loads((tmp_path / "out" / "a.json").read_text())
            == json.loads((tmp_path / "a.json").read_text()))


def test_unresolved_relations_survive_a_round_trip(tmp_path):
    path = write_ref(tmp_path, [box("cup", 50, 50)], [rel(1, "cup", "left of", "spoon")])
    ann = read_reference_single(path)
    write_voc(ann, tmp_path / "f.xml")
    assert read_voc(tmp_path / "f.xml").unresolved == ann.unresolved
    write_reference([read_voc(tmp_path / "f.xml")], tmp_path / "o" / "f.json")
    preds = json.loads((tmp_path / "o" / "f.json").read_text())[0]["predicates"]
    assert [(p["subject_label"], p["object_label"]) for p in preds] == [("cup", "spoon")]
