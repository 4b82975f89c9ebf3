"""The Scene-Graph-Benchmark h5 decodes, as its loader does, back to the original boxes."""

import json

import h5py
import numpy as np
import pytest

from labelimg_rel.dataset import Dataset
from labelimg_rel.export import DICTS_NAME, H5_NAME, ExportOptions, export_vg
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.paths import load_label_set
from tests.conftest import make_image


@pytest.fixture
def sgg(tmp_path):
    folder = tmp_path / "img"
    anns = []
    for i in range(10):
        make_image(folder / f"f{i}.png", (1920, 1080))
        ann = ImageAnnotation(filename=f"f{i}.png", width=1920, height=1080)
        if i != 3:  # f3 has no boxes at all
            ann.add_box("red container", (100 + i, 700, 333 + i, 851))
            ann.add_box("robot manipulator", (1001, 13, 1917, 517 + i))
            if i != 5:  # f5 has boxes but no relations
                ann.add_relation(2, "above", 1)
                ann.add_relation(1, "below", 2)
        anns.append(ann)
        write_voc(ann, folder / f"f{i}.xml")
    export_vg(Dataset(folder), str(tmp_path / "vg"), load_label_set(),
              ExportOptions(sgg=True, test_fraction=0.3, seed=4, include_unlabelled=True))
    h5 = h5py.File(tmp_path / "vg" / H5_NAME, "r")
    yield h5, json.loads((tmp_path / "vg" / DICTS_NAME).read_text()), anns
    h5.close()


def decode(h5, i, width, height):
    """Scene-Graph-Benchmark's load_graphs: cx,cy,w,h -> x1,y1,x2,y2, then to image pixels."""
    first, last = h5["img_to_first_box"][i], h5["img_to_last_box"][i]
    boxes = h5["boxes_1024"][first:last + 1].astype(np.float64)
    boxes[:, :2] = boxes[:, :2] - boxes[:, 2:] / 2
    boxes[:, 2:] = boxes[:, :2] + boxes[:, 2:]
    return boxes * max(width, height) / 1024


def test_boxes_decode_within_the_encoding_rounding(sgg):
    h5, _, anns = sgg
    for i, ann in enumerate(anns):
        if not ann.boxes:
            continue
        got = decode(h5, i, ann.width, ann.height)
        want = np.array([b.rect for b in ann.boxes.values()], dtype=np.float64)
        assert np.abs(got - want).max() <= 2 * 1920 / 1024 + 1e-9  # 2 units at 1024 scale
        assert (got[:, 2:] >= got[:, :2]).all()


def test_labels_predicates_and_dicts(sgg):
    h5, dicts, anns = sgg
    assert h5["labels"].shape == (18, 1) and h5["labels"][:].min() >= 1
    assert dicts["idx_to_label"]["1"] == "red container"
    assert sorted(int(k) for k in dicts["idx_to_label"]) == list(range(1, 5))
    assert sorted(int(k) for k in dicts["idx_to_predicate"]) == list(range(1, 5))
    preds = [dicts["idx_to_predicate"][str(p)] for p in h5["predicates"][:, 0]]
    assert preds[:2] == ["above", "below"]
    assert dicts["object_count"] == {"red container": 9, "robot manipulator": 9}
    assert set(dicts) == {"label_to_idx", "idx_to_label", "predicate_to_idx", "idx_to_predicate",
                          "attribute_to_idx", "idx_to_attribute", "object_count",
                          "predicate_count", "attribute_count"}
    assert h5["attributes"].shape == (18, 10) and not h5["attributes"][:].any()


def test_index_ranges_split_and_empty_images(sgg):
    h5, _, anns = sgg
    fb, lb = h5["img_to_first_box"][:], h5["img_to_last_box"][:]
    fr, lr = h5["img_to_first_rel"][:], h5["img_to_last_rel"][:]
    assert fb[3] == lb[3] == -1 and fr[3] == lr[3] == -1  # no boxes
    assert fr[5] == lr[5] == -1 and fb[5] >= 0  # boxes but no relations
    rels = h5["relationships"][:]
    for i in range(10):
        if fr[i] >= 0:
            assert ((rels[fr[i]:lr[i] + 1] >= fb[i]) & (rels[fr[i]:lr[i] + 1] <= lb[i])).all()
    assert set(h5["split"][:].tolist()) <= {0, 2} and int((h5["split"][:] == 2).sum()) == 3
    assert h5["robot_positions"].shape == (10, 3) and np.isnan(h5["robot_positions"][:]).all()
