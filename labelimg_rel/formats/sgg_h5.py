"""Scene-Graph-Benchmark files: ``VG-SGG-with-attri.h5`` and ``VG-SGG-dicts-with-attri.json``.

Boxes are stored as (cx, cy, w, h) scaled so the image's long side is 1024 (and 512), which the
loader decodes back with ``x1 = cx - w/2, x2 = x1 + w`` times ``max(W, H) / 1024``. Labels and
predicates are 1-based; ``img_to_first_*`` / ``img_to_last_*`` are inclusive, -1 when an image has
none. Row i of every per-image dataset is entry i of image_data.json. ``robot_positions`` (I, 3)
carries the SRI-Graph input, NaN where unknown.
"""

from __future__ import annotations

import random
from collections import Counter
from typing import Any

import numpy as np

SPLIT_TRAIN, SPLIT_TEST = 0, 2


def index_map(preferred: list[str], seen: list[str]) -> dict[str, int]:
    """1-based indices: the predefined order first, then extras in first-seen order."""
    return {name: i + 1 for i, name in enumerate(dict.fromkeys([*preferred, *seen]))}


def make_split(n_images: int, test_fraction: float, seed: int) -> np.ndarray:
    n_test = int(round(n_images * test_fraction))
    chosen = set(random.Random(seed).sample(range(n_images), n_test)) if n_test else set()
    return np.array([SPLIT_TEST if i in chosen else SPLIT_TRAIN for i in range(n_images)],
                    dtype=np.int32)


def _scaled(obj: dict[str, Any], scale: float) -> list[int]:
    w, h = obj["w"] * scale, obj["h"] * scale
    cx, cy = obj["x"] * scale + w / 2, obj["y"] * scale + h / 2
    return [int(round(cx)), int(round(cy)), max(1, int(round(w))), max(1, int(round(h)))]


def sgg_arrays(vg: dict[str, list[Any]], label_idx: dict[str, int], predicate_idx: dict[str, int],
               split: np.ndarray) -> dict[str, np.ndarray]:
    images, graphs = vg["image_data.json"], vg["scene_graphs.json"]
    labels, b1024, b512, rels, preds = [], [], [], [], []
    first_box, last_box, first_rel, last_rel, robots = [], [], [], [], []
    for info, graph in zip(images, graphs, strict=True):
        long_side = max(info["width"], info["height"])
        box_index = {}
        start = len(labels)
        for obj in graph["objects"]:
            box_index[obj["object_id"]] = len(labels)
            labels.append(label_idx[obj["names"][0]])
            b1024.append(_scaled(obj, 1024 / long_side))
            b512.append(_scaled(obj, 512 / long_side))
        first_box.append(start if len(labels) > start else -1)
        last_box.append(len(labels) - 1 if len(labels) > start else -1)
        rstart = len(rels)
        for rel in graph["relationships"]:
            rels.append([box_index[rel["subject_id"]], box_index[rel["object_id"]]])
            preds.append(predicate_idx[rel["predicate"]])
        first_rel.append(rstart if len(rels) > rstart else -1)
        last_rel.append(len(rels) - 1 if len(rels) > rstart else -1)
        rp = info.get("robot_position")
        robots.append([rp["x"], rp["y"], rp["z"]] if rp else [np.nan] * 3)
    n = len(labels)
    return {
        "labels": np.array(labels, dtype=np.int64).reshape(n, 1),
        "boxes_1024": np.array(b1024, dtype=np.int32).reshape(n, 4),
        "boxes_512": np.array(b512, dtype=np.int32).reshape(n, 4),
        "attributes": np.zeros((n, 10), dtype=np.int64),
        "img_to_first_box": np.array(first_box, dtype=np.int64),
        "img_to_last_box": np.array(last_box, dtype=np.int64),
        "relationships": np.array(rels, dtype=np.int64).reshape(len(rels), 2),
        "predicates": np.array(preds, dtype=np.int64).reshape(len(preds), 1),
        "img_to_first_rel": np.array(first_rel, dtype=np.int64),
        "img_to_last_rel": np.array(last_rel, dtype=np.int64),
        "split": np.asarray(split, dtype=np.int32),
        "robot_positions": np.array(robots, dtype=np.float32).reshape(len(images), 3),
    }


def sgg_dicts(vg: dict[str, list[Any]], label_idx: dict[str, int],
              predicate_idx: dict[str, int]) -> dict[str, Any]:
    objects = Counter(o["names"][0] for g in vg["scene_graphs.json"] for o in g["objects"])
    predicates = Counter(r["predicate"] for g in vg["scene_graphs.json"]
                         for r in g["relationships"])
    return {
        "label_to_idx": label_idx,
        "idx_to_label": {str(i): name for name, i in label_idx.items()},
        "predicate_to_idx": predicate_idx,
        "idx_to_predicate": {str(i): name for name, i in predicate_idx.items()},
        "attribute_to_idx": {}, "idx_to_attribute": {},
        "object_count": dict(objects), "predicate_count": dict(predicates),
        "attribute_count": {},
    }


def write_h5(path: str, arrays: dict[str, np.ndarray]) -> None:
    """Write the datasets with h5py (the optional [sgg] extra); the caller makes it atomic."""
    try:
        import h5py
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise RuntimeError("--sgg needs h5py: pip install 'labelimg-rel[sgg]'") from exc
    with h5py.File(path, "w") as fh:
        for name, data in arrays.items():
            fh.create_dataset(name, data=data)
