"""The core refuses to save over a file that someone else changed since it was opened."""

import os

import pytest

from labelimg_rel.dataset import Dataset
from labelimg_rel.errors import ConflictError
from labelimg_rel.formats.voc import read_voc


@pytest.fixture
def two_sessions(demo_data):
    labels = demo_data["labels"]
    return Dataset(demo_data["images"], labels), Dataset(demo_data["images"], labels)


def _labelled(dataset):
    return next(n for n in dataset.images if dataset.annotation_path(n) and
                dataset.annotation_path(n).endswith(".xml"))


def test_second_writer_gets_a_conflict_and_the_first_writers_work_stays(two_sessions):
    a, b = two_sessions
    name = _labelled(a)
    ann_a, _ = a.load(name)
    ann_b, _ = b.load(name)
    ann_a.add_box("cup", (1, 1, 20, 20))
    a.save(name, ann_a)
    saved_by_a = open(a.save_path(name), "rb").read()
    ann_b.add_box("bowl", (30, 30, 60, 60))
    with pytest.raises(ConflictError, match="changed on disk"):
        b.save(name, ann_b)
    assert open(a.save_path(name), "rb").read() == saved_by_a
    b.save(name, ann_b, force=True)  # the user chose "keep mine"
    assert "bowl" in [x.label for x in read_voc(b.save_path(name)).boxes.values()]


def test_a_new_file_created_by_someone_else_is_a_conflict(demo_data, two_sessions):
    a, b = two_sessions
    name = next(n for n in a.images if a.annotation_path(n) is None)
    ann_a = a.new_annotation(name)
    a.load(name)
    b.load(name)
    ann_b = b.new_annotation(name)
    a.save(name, ann_a)
    with pytest.raises(ConflictError):
        b.save(name, ann_b)


def test_touch_without_change_is_no_conflict_and_own_saves_are_tracked(two_sessions):
    a, _ = two_sessions
    name = _labelled(a)
    ann, _ = a.load(name)
    path = a.save_path(name)
    os.utime(path, ns=(1, 1))  # e.g. a backup tool touched it
    a.save(name, ann)
    a.save(name, ann)  # our own previous save is not someone else's change
