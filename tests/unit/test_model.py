import pytest

from labelimg_rel.errors import ModelError
from labelimg_rel.model import ImageAnnotation, LabelSet


def test_ids_are_stable_and_relations_reference_ids(two_cups):
    assert list(two_cups.boxes) == [1, 2, 3]
    rel = two_cups.relations[1]
    assert (rel.subject_id, rel.predicate, rel.object_id) == (1, "left of", 2)
    two_cups.remove_box(1)
    assert two_cups.add_box("cup", (0, 0, 5, 5)).id == 4  # ids never reused within an image


def test_removing_a_box_removes_its_relations_and_returns_them(two_cups):
    box, gone = two_cups.remove_box(2)
    assert box.id == 2 and sorted(r.id for r in gone) == [1, 2]
    assert two_cups.relations == {}
    two_cups.insert_box(box)
    for rel in gone:
        two_cups.insert_relation(rel)
    assert len(two_cups.relations) == 2


@pytest.mark.parametrize("subject,obj,reason", [
    (1, 9, "missing box"), (1, 1, "itself"), (1, 2, "already"),
])
def test_invalid_relations_are_refused(two_cups, subject, obj, reason):
    with pytest.raises(ModelError, match=reason):
        two_cups.add_relation(subject, "left of", obj)
    assert len(two_cups.relations) == 2


def test_predicate_change_and_reverse_refuse_duplicates(two_cups):
    two_cups.add_relation(2, "left of", 1, relation_id=3)
    two_cups.add_relation(1, "above", 2, relation_id=4)
    with pytest.raises(ModelError, match="already"):
        two_cups.reverse_relation(1)  # would repeat relation 3
    with pytest.raises(ModelError, match="already"):
        two_cups.set_predicate(4, "left of")  # would repeat relation 1
    assert two_cups.relations[1].key == (1, "left of", 2)
    assert two_cups.relations[4].key == (1, "above", 2)
    two_cups.set_predicate(3, "right of")
    two_cups.reverse_relation(1)
    assert two_cups.relations[1].key == (2, "left of", 1)


def test_boxes_are_ordered_rounded_and_clamped():
    ann = ImageAnnotation(filename="x.png", width=100, height=50)
    box = ann.add_box("a", (120.4, 60, -5, 10.6))
    assert box.rect == (0, 11, 100, 50)
    assert all(isinstance(v, int) for v in box.rect)
    with pytest.raises(ModelError):
        ann.add_box("a", (float("nan"), 0, 1, 1))


def test_label_set_keeps_unknown_labels_in_first_seen_order(two_cups):
    labels = LabelSet(["robot manipulator"], ["left of"])
    labels.absorb(two_cups)
    assert labels.classes == ["robot manipulator", "cup"]
    assert labels.predicates == ["left of", "below"]


def test_relation_index_follows_every_edit(two_cups):
    """find_relation / related_pairs are indexed; each mutator must keep the index true."""
    ann = two_cups
    assert ann.find_relation(1, "left of", 2).id == 1
    ann.set_predicate(1, "right of")
    assert ann.find_relation(1, "left of", 2) is None
    assert ann.find_relation(1, "right of", 2).id == 1
    ann.reverse_relation(1)
    assert ann.find_relation(2, "right of", 1).id == 1 and (1, 2) not in ann.related_pairs()
    rel = ann.remove_relation(1)
    assert ann.find_relation(2, "right of", 1) is None
    ann.insert_relation(rel)
    ann.sort_by_id()
    assert ann.find_relation(2, "right of", 1) is rel
    box, gone = ann.remove_box(2)
    assert ann.related_pairs() == set() and {r.id for r in gone} == {1, 2}
    ann.insert_box(box)
    for r in gone:
        ann.insert_relation(r)
    assert ann.related_pairs() == {(2, 1), (3, 2)}
    ann.relations.pop(2)  # changed behind the model's back: the index notices
    assert ann.find_relation(3, "below", 2) is None
    copy = ann.copy()
    copy.add_relation(1, "left of", 2)
    assert ann.find_relation(1, "left of", 2) is None


def test_relation_ids_stay_within_32_bits(two_cups):
    from labelimg_rel.model import MAX_ID

    two_cups.add_relation(2, "left of", 1, relation_id=MAX_ID)
    assert [two_cups.add_relation(1, p, 2).id for p in ("above", "below")] == [3, 4]
    with pytest.raises(ModelError, match="between 1 and"):
        two_cups.add_relation(1, "on", 2, relation_id=MAX_ID + 1)
    with pytest.raises(ModelError, match="between 1 and"):
        two_cups.add_box("cup", (0, 0, 5, 5), box_id=2**31)
