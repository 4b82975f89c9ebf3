"""Prediction files are read in the folder's terms: SGB's custom output (written here in its
layout and its resized image space), our prediction JSON and COCO detection results give every
box back in frame pixels within 1 px, labels and predicates by the folder's names, and unknown
names and images kept and reported."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.model import LabelSet
from labelimg_rel.predictions import load_predictions

LABELS = LabelSet(["red container", "orange container", "robot manipulator"],
                  ["left of", "right of", "above", "below"])
SIZES = {"wide.jpg": (1920, 1080), "vga.jpg": (640, 480), "tall.jpg": (1080, 1920)}
# Truth in frame pixels: (label, box) per image.
TRUTH = {"wide.jpg": [("red container", (361, 682, 591, 832)),
                      ("robot manipulator", (1200, 100, 1700, 900))],
         "vga.jpg": [("orange container", (10, 20, 200, 300)), ("spoon", (300, 40, 420, 90))],
         "tall.jpg": [("robot manipulator", (50, 1500, 1000, 1900))]}


def sgb_test_size(w, h, min_size=600, max_size=1000):
    """SGB's test-time Resize.get_size, as the test reads it: (width, height) fed to the model."""
    size = min_size
    lo, hi = float(min(w, h)), float(max(w, h))
    if hi / lo * size > max_size:
        size = int(round(max_size * lo / hi))
    if (w <= h and w == size) or (h <= w and h == size):
        return w, h
    return (size, int(size * h / w)) if w < h else (int(size * w / h), size)


@pytest.fixture
def folder(tmp_path):
    for name, size in SIZES.items():
        make_image(tmp_path / "images" / name, size)
    return tmp_path


def write_sgb(out, image_dir):
    classes = ["__background__", "red container", "Orange_Container", "robot manipulator",
               "spoon"]
    predicates = ["__background__", "left of", "right of", "above", "below", "touching"]
    files = [os.path.join(image_dir, n) for n in SIZES] + ["/elsewhere/not_here.jpg"]
    pred = {}
    for idx, name in enumerate(list(SIZES) + ["not_here.jpg"]):
        w, h = SIZES.get(name, (800, 600))
        iw, ih = sgb_test_size(w, h)
        boxes = [[x1 * iw / w, y1 * ih / h, x2 * iw / w, y2 * ih / h]
                 for _l, (x1, y1, x2, y2) in TRUTH.get(name, [])]
        labels = [classes.index({"orange container": "Orange_Container"}.get(lab, lab))
                  for lab, _b in TRUTH.get(name, [])]
        n = len(boxes)
        pairs = [[0, 1], [1, 0]] if n > 1 else []
        all_scores = [[0.1, 0.5, 0.1, 0.1, 0.1, 0.1], [0.1, 0.05, 0.05, 0.1, 0.1, 0.6]][:len(pairs)]
        pred[str(idx)] = {"bbox": boxes, "bbox_labels": labels,
                          "bbox_scores": [0.9 - 0.1 * i for i in range(n)],
                          "rel_pairs": pairs, "rel_labels": [int(np.argmax(s[1:])) + 1
                                                             for s in all_scores],
                          "rel_scores": [max(s[1:]) for s in all_scores],
                          "rel_all_scores": all_scores}
    (out / "custom_prediction.json").write_text(json.dumps(pred))
    (out / "custom_data_info.json").write_text(json.dumps(
        {"idx_to_files": files, "ind_to_classes": classes, "ind_to_predicates": predicates}))
    return str(out / "custom_prediction.json")


def check_boxes(preds):
    for name, truth in TRUTH.items():
        frame = preds.frame(name, *SIZES[name])
        assert frame.labels == [lab for lab, _b in truth]
        assert np.abs(frame.boxes - np.array([b for _l, b in truth], float)).max() <= 1.0, name


def test_sgb_custom_output_boxes_come_back_in_frame_pixels_names_by_the_folder(folder):
    path = write_sgb(folder, str(folder / "images"))
    preds = load_predictions(path, sorted(SIZES), LABELS)
    assert preds.fmt == "sgb" and preds.space == "resized"
    assert sgb_test_size(1920, 1080) == (999, 562)  # not one scale for both axes
    check_boxes(preds)
    assert preds.missing == ["not_here.jpg"]
    assert preds.unknown_classes == ["spoon"] and preds.unknown_predicates == ["touching"]
    wide = preds.frame("wide.jpg", 1920, 1080)
    assert wide.predicates == ["left of", "touching"]  # unknown kept, not dropped
    assert wide.score_of(1, "touching", preds.predicates) == pytest.approx(0.6)
    assert "1 named but not in the folder" in preds.summary()


def test_our_prediction_json_reads_objects_lists_and_score_vectors(folder):
    doc = {"format": "labelimg-rel-predictions", "version": 1,
           "predicates": ["left of", "right of", "Above"],
           "images": [{"file": f"some/dir/{name}",
                       "boxes": [{"label": lab, "box": list(b), "score": 0.8}
                                 for lab, b in TRUTH[name]],
                       "relations": ([{"subject": 0, "object": 1, "scores": [0.2, 0.7, 0.1]},
                                      [1, 0, "beside", 0.4]] if len(TRUTH[name]) > 1 else [])}
                      for name in SIZES]}
    path = folder / "preds.json"
    path.write_text(json.dumps(doc))
    preds = load_predictions(str(path), sorted(SIZES), LABELS)
    check_boxes(preds)
    assert preds.predicates[:3] == ["left of", "right of", "above"]  # by the folder's spelling
    assert preds.unknown_classes == ["spoon"] and preds.unknown_predicates == ["beside"]
    frame = preds.frame("wide.jpg", 1920, 1080)
    assert frame.predicates == ["right of", "beside"]
    assert frame.score_of(0, "left of", preds.predicates) == pytest.approx(0.2)


def test_coco_detection_results_read_with_their_coco_file(folder):
    coco = {"images": [{"id": 7 + i, "file_name": n, "width": SIZES[n][0],
                        "height": SIZES[n][1]} for i, n in enumerate(SIZES)],
            "categories": [{"id": 3, "name": "red container"}, {"id": 4, "name": "spoon"},
                           {"id": 5, "name": "orange container"},
                           {"id": 9, "name": "Robot Manipulator"}]}
    ids = {c["name"].lower(): c["id"] for c in coco["categories"]}
    results = [{"image_id": 7 + i, "category_id": ids[lab], "score": 0.5,
                "bbox": [b[0], b[1], b[2] - b[0], b[3] - b[1]]}
               for i, n in enumerate(SIZES) for lab, b in TRUTH[n]]
    (folder / "coco.json").write_text(json.dumps(coco))
    (folder / "results.json").write_text(json.dumps(results))
    preds = load_predictions(str(folder / "results.json"), sorted(SIZES), LABELS,
                             str(folder / "coco.json"))
    check_boxes(preds)
    assert preds.fmt == "coco" and preds.unknown_classes == ["spoon"]


def test_a_relation_naming_a_missing_box_is_refused_in_one_line(folder, capsys):
    path = write_sgb(folder, str(folder / "images"))
    doc = json.loads(open(path).read())
    doc["0"]["rel_pairs"][0] = [0, 5]
    (folder / "custom_prediction.json").write_text(json.dumps(doc))
    with pytest.raises(AnnotationFileError, match="rel_pairs: index 5 out of range"):
        load_predictions(path, sorted(SIZES), LABELS)
    assert main(["eval", str(folder / "images"), "--predictions", path]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "custom_prediction.json" in err[0]


def test_sgb_predictions_without_their_info_file_say_what_is_missing(folder):
    path = write_sgb(folder, str(folder / "images"))
    os.remove(folder / "custom_data_info.json")
    with pytest.raises(AnnotationFileError, match="custom_data_info.json"):
        load_predictions(path, sorted(SIZES), LABELS)


def test_a_prediction_file_over_the_annotation_size_limit_is_read(folder):
    """A dataset's predictions outgrow the 64 MiB limit of one annotation file."""
    from labelimg_rel.limits import MAX_ANNOTATION_BYTES

    path = folder / "big.json"
    doc = json.dumps({"format": "labelimg-rel-predictions", "version": 1, "images": [
        {"file": "vga.jpg", "boxes": [{"label": "spoon", "box": [1, 2, 3, 4], "score": 0.5}],
         "relations": []}]})
    with open(path, "w") as f:
        f.write(doc[:-1] + " " * (MAX_ANNOTATION_BYTES + 1024) + doc[-1])
    preds = load_predictions(str(path), sorted(SIZES), LABELS)
    assert len(preds) == 1 and preds.unknown_classes == ["spoon"]
