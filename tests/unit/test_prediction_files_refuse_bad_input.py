"""A damaged or foreign prediction file is refused with one line naming it (exit 2), never a
traceback, whatever part of it is wrong; nothing in the folder changes."""

from __future__ import annotations

import copy
import json
import os
import random

import pytest
from conftest import make_image

from labelimg_rel.cli import main

GOOD_SGB = {"0": {"bbox": [[1, 2, 30, 40], [50, 60, 90, 99]], "bbox_labels": [1, 2],
                  "bbox_scores": [0.9, 0.8], "rel_pairs": [[0, 1]], "rel_labels": [1],
                  "rel_scores": [0.7], "rel_all_scores": [[0.1, 0.7, 0.2]]}}
INFO = {"idx_to_files": ["a.jpg"], "ind_to_classes": ["__background__", "cup", "bowl"],
        "ind_to_predicates": ["__background__", "left of", "right of"]}
GOOD_OURS = {"format": "labelimg-rel-predictions", "version": 1, "predicates": ["on"],
             "images": [{"file": "a.jpg",
                         "boxes": [{"label": "cup", "box": [1, 2, 30, 40], "score": 0.9},
                                   {"label": "bowl", "box": [5, 6, 70, 80], "score": 0.5}],
                         "relations": [{"subject": 0, "object": 1, "predicate": "on",
                                        "score": 0.4, "scores": [0.4]}]}]}
GOOD_COCO = [{"image_id": 1, "category_id": 3, "bbox": [1, 2, 3, 4], "score": 0.5}]
BAD_VALUES = [None, "x", -1, 10**6, 1.5, float("nan"), [], {}, [[1]], True, "1e999"]


def leaves(doc, path=()):
    """Every (path, value) in a parsed JSON document."""
    yield path, doc
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from leaves(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from leaves(v, (*path, i))


def mutated(doc, rng):
    out = copy.deepcopy(doc)
    paths = [p for p, _v in leaves(out) if p]
    path = rng.choice(paths)
    parent = out
    for k in path[:-1]:
        parent = parent[k]
    if rng.random() < 0.25 and isinstance(parent, dict):
        del parent[path[-1]]
    else:
        parent[path[-1]] = rng.choice(BAD_VALUES)
    return out


@pytest.mark.parametrize("kind", ["sgb", "ours", "coco"])
def test_damaged_prediction_files_are_refused_in_one_line(tmp_path, capsys, kind):
    images = tmp_path / "images"
    make_image(images / "a.jpg", (100, 100))
    (tmp_path / "custom_data_info.json").write_text(json.dumps(INFO))
    coco = tmp_path / "coco.json"
    coco.write_text(json.dumps({"images": [{"id": 1, "file_name": "a.jpg"}],
                                "categories": [{"id": 3, "name": "cup"}]}))
    good = {"sgb": GOOD_SGB, "ours": GOOD_OURS, "coco": GOOD_COCO}[kind]
    path = tmp_path / ("custom_prediction.json" if kind == "sgb" else "p.json")
    before = sorted(os.listdir(images))
    rng = random.Random(kind)
    outcomes = set()
    for i in range(120):
        doc = mutated(good, rng) if i else good
        text = json.dumps(doc, allow_nan=True)
        if i % 17 == 5:
            text = text[: len(text) // 2]  # truncated
        path.write_text(text)
        extra = ["--coco", str(coco)] if kind == "coco" else []
        code = main(["eval", str(images), "--predictions", str(path), *extra])
        captured = capsys.readouterr()
        outcomes.add(code)
        assert code in (0, 1, 2), (doc, code)
        if code == 2:
            lines = captured.err.strip().splitlines()
            assert len(lines) == 1 and str(tmp_path) in lines[0], (doc, captured.err)
    assert 2 in outcomes and 0 in outcomes
    assert sorted(os.listdir(images)) == before
