"""The fast ways of reading a model's output give what the careful ways give: the window's lazy
reading converts a frame when it is asked for (and names a bad frame then, not before), the
vectorised reading refuses a ragged row it cannot align, and eval's labels read by a worker
process arrive in the folder's order as the in-process reading gives them."""

from __future__ import annotations

import json
import random

import numpy as np
import pytest
from conftest import make_image

from labelimg_rel.dataset import Dataset
from labelimg_rel.dataset_workers import load_batch
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.predictions_files import read_prediction_file
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation, LabelSet
from labelimg_rel.predictions import load_predictions
from labelimg_rel.predictions_labels import LabelReads

LABELS = LabelSet(["cup", "bowl"], ["left of", "right of"])
NAMES = [f"f{i:02d}.jpg" for i in range(12)]


def write_sgb(tmp_path, bad_frame: int | None = None) -> str:
    rng = random.Random(5)
    pred = {}
    for i, _name in enumerate(NAMES):
        boxes = [[rng.uniform(0, 300), rng.uniform(0, 300), 0, 0] for _ in range(3)]
        for b in boxes:
            b[2], b[3] = b[0] + 50, b[1] + 40
        scores = [[rng.random() for _ in range(3)] for _ in range(4)]
        pred[str(i)] = {"bbox": boxes, "bbox_labels": [1, 2, 1],
                        "bbox_scores": [0.9, 0.8, 0.7],
                        "rel_pairs": [[0, 1], [1, 0], [2, 1], [1, 2]],
                        "rel_labels": [int(np.argmax(s[1:])) + 1 for s in scores],
                        "rel_scores": [max(s[1:]) for s in scores], "rel_all_scores": scores}
    if bad_frame is not None:
        pred[str(bad_frame)]["rel_pairs"][0] = [0, 7]  # no box 7
    (tmp_path / "custom_prediction.json").write_text(json.dumps(pred))
    (tmp_path / "custom_data_info.json").write_text(json.dumps(
        {"idx_to_files": [f"/x/{n}" for n in NAMES],
         "ind_to_classes": ["__background__", "cup", "bowl"],
         "ind_to_predicates": ["__background__", "left of", "right of"]}))
    return str(tmp_path / "custom_prediction.json")


def same_frames(a, b):
    for name in NAMES:
        fa, fb = a.frame(name, 800, 600), b.frame(name, 800, 600)
        assert fa.labels == fb.labels and fa.predicates == fb.predicates
        for x, y in ((fa.boxes, fb.boxes), (fa.scores, fb.scores), (fa.pairs, fb.pairs),
                     (fa.rel_scores, fb.rel_scores), (fa.rel_all, fb.rel_all)):
            assert np.array_equal(x, y)


def test_lazy_reading_gives_the_frames_the_full_reading_gives(tmp_path):
    path = write_sgb(tmp_path)
    eager = load_predictions(path, NAMES, LABELS)
    lazy = load_predictions(path, NAMES, LABELS, lazy=True)
    assert lazy.images.pending() == len(NAMES) and eager.images.pending() == 0
    assert lazy.frame(NAMES[3], 800, 600) is not None
    assert lazy.images.pending() == len(NAMES) - 1  # only the frame asked for was converted
    same_frames(eager, lazy)
    assert lazy.summary() == eager.summary()


def test_lazy_reading_names_a_bad_frame_when_it_is_shown(tmp_path):
    path = write_sgb(tmp_path, bad_frame=4)
    with pytest.raises(AnnotationFileError, match="image 4 rel_pairs"):
        load_predictions(path, NAMES, LABELS)  # the full reading refuses the file
    lazy = load_predictions(path, NAMES, LABELS, lazy=True)
    assert lazy.frame(NAMES[0], 800, 600) is not None
    with pytest.raises(AnnotationFileError, match="image 4 rel_pairs"):
        lazy.frame(NAMES[4], 800, 600)


def test_a_ragged_score_row_is_refused_not_realigned(tmp_path):
    path = write_sgb(tmp_path)
    doc = json.loads(open(path).read())
    # one row one number short, another one long: the totals still agree
    doc["2"]["rel_all_scores"][0] = doc["2"]["rel_all_scores"][0][:2]
    doc["2"]["rel_all_scores"][1] = doc["2"]["rel_all_scores"][1] + [0.5]
    open(path, "w").write(json.dumps(doc))
    with pytest.raises(AnnotationFileError, match="image 2 rel_all_scores"):
        read_prediction_file(path)


def labelled_folder(tmp_path, n=30):
    folder = tmp_path / "images"
    for i in range(n):
        name = f"{i:03d}.jpg"
        make_image(folder / name, (64, 48))
        if i % 7 == 3:
            continue  # unlabelled
        ann = ImageAnnotation(filename=name, width=64, height=48)
        ann.add_box("cup", (1, 1, 10 + i % 5, 10))
        ann.add_box("bowl", (20, 20, 40, 40))
        ann.add_relation(1, "left of", 2)
        write_voc(ann, str(folder / f"{i:03d}.xml"))
    (folder / "005.xml").write_text("<annotation><object>")  # unreadable
    return Dataset(str(folder))


@pytest.mark.parametrize("worker", [False, True])
def test_labels_read_beside_the_predictions_arrive_in_folder_order(tmp_path, worker,
                                                                   monkeypatch):
    import labelimg_rel.predictions_labels as reads_module

    monkeypatch.setattr(reads_module, "CHUNK", 4)  # several chunks: some taken back here
    dataset = labelled_folder(tmp_path)
    want = load_batch(dataset.images, vg=True, dataset=dataset)
    reads = LabelReads(dataset, worker=worker)
    assert (reads.pool is not None) == worker
    got = list(reads.results())
    assert reads.pool is None  # stopped once read
    assert [(r and (r.labels, r.boxes, r.pairs), e) for r, e, _n in got] == \
        [(r and (r.labels, r.boxes, r.pairs), e) for r, e, _n in want]
    assert sum(e is not None for _r, e, _n in got) == 1


def test_lazy_reading_finds_each_frame_in_the_bytes_without_parsing_the_rest(tmp_path):
    from labelimg_rel.formats.sgb_scan import sgb_spans

    path = write_sgb(tmp_path)
    data = open(path, "rb").read()
    spans = sgb_spans(data)
    assert sorted(spans, key=int) == [str(i) for i in range(len(NAMES))]
    assert json.loads(data[slice(*spans["3"])]) == json.loads(data)["3"]
    # laid out otherwise (spaces, a BOM): found all the same
    spaced = json.dumps(json.loads(data), indent=2).encode()
    assert sgb_spans(b"\xef\xbb\xbf" + spaced).keys() == spans.keys()
    # not SGB's layout, or truncated: None, and the full parser names what is wrong
    for bad in (data[:len(data) // 2], b'{"0": {"a": {"b": 1}}}', b'[1, 2]', data + b"x",
                b'{"format": "labelimg-rel-predictions"}'):
        assert sgb_spans(bad) is None
    open(path, "wb").write(data[:len(data) // 2])
    with pytest.raises(AnnotationFileError):
        load_predictions(path, NAMES, LABELS, lazy=True)


def test_a_frame_whose_bytes_are_broken_is_named_when_it_is_shown(tmp_path):
    path = write_sgb(tmp_path)
    text = open(path).read()
    start = text.index('"5": {')
    cut = text.index("rel_scores", start)
    open(path, "w").write(text[:cut] + "rel_scores\": [0.5, oops" + text[text.index("]", cut):])
    lazy = load_predictions(path, NAMES, LABELS, lazy=True)
    assert lazy.frame(NAMES[4], 800, 600) is not None
    with pytest.raises(AnnotationFileError, match="image 5"):
        lazy.frame(NAMES[5], 800, 600)


@pytest.mark.parametrize("chunk", [1, 5, 100])
def test_sgb_output_read_a_chunk_at_a_time_gives_the_whole_files_frames(tmp_path, chunk,
                                                                         monkeypatch):
    """eval parses SGB's output a few entries at a time (their memory reused): the frames
    are those of the whole-file parse, a repeated index keeps its last entry, and a bad
    entry in a later chunk gets the careful reader's message."""
    import labelimg_rel.formats.predictions_files as files

    monkeypatch.setattr(files, "SGB_CHUNK", chunk)
    path = write_sgb(tmp_path)
    calls = []
    real = files.read_sgb_chunked
    monkeypatch.setattr(files, "read_sgb_chunked", lambda *a: calls.append(1) or real(*a))
    chunked = load_predictions(path, NAMES, LABELS)
    assert calls and chunked.fmt == "sgb"
    whole = files.read_sgb(json.loads(open(path).read()), path)
    same_frames(chunked, load_predictions(path, NAMES, LABELS, lazy=True))  # entry by entry
    assert [im.file for im in chunked.images.values()] == [im.file for im in whole.images]
    text = open(path).read()
    repeated = text[:-1] + ', "3": ' + json.dumps(json.loads(text)["7"]) + "}"
    open(path, "w").write(repeated)
    again = load_predictions(path, NAMES, LABELS)
    assert np.array_equal(again.images[NAMES[3]].boxes, chunked.images[NAMES[7]].boxes)
    assert list(again.images) == list(chunked.images)  # in the first one's place
    write_sgb(tmp_path, bad_frame=9)
    with pytest.raises(AnnotationFileError) as careful:
        files.read_sgb(json.loads(open(path).read()), path)
    with pytest.raises(AnnotationFileError) as got:
        load_predictions(path, NAMES, LABELS)
    assert str(got.value) == str(careful.value) and "image 9" in str(got.value)
