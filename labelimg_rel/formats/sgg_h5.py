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

from .vg import VGExport

SPLIT_TRAIN, SPLIT_TEST = 0, 2


def index_map(preferred: list[str], seen: list[str]) -> dict[str, int]:
    """1-based indices: the predefined order first, then extras in first-seen order."""
    return {name: i + 1 for i, name in enumerate(dict.fromkeys([*preferred, *seen]))}


def make_split(n_images: int, test_fraction: float, seed: int) -> np.ndarray:
    n_test = int(round(n_images * test_fraction))
    chosen = set(random.Random(seed).sample(range(n_images), n_test)) if n_test else set()
    return np.array([SPLIT_TEST if i in chosen else SPLIT_TRAIN for i in range(n_images)],
                    dtype=np.int32)


def _scaled(xywh: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """(cx, cy, w, h) at ``scale`` per box, rounded half to even as Python's round()."""
    w, h = xywh[:, 2] * scale, xywh[:, 3] * scale
    cx, cy = xywh[:, 0] * scale + w / 2, xywh[:, 1] * scale + h / 2
    return np.stack([np.round(cx), np.round(cy), np.maximum(1, np.round(w)),
                     np.maximum(1, np.round(h))], axis=1).astype(np.int32)


_F32_MAX = float(np.finfo(np.float32).max)


def _float32(rows: list, width: int) -> np.ndarray:
    """float32 columns; a value beyond float32's range (a robot 1e300 m away: corrupt, kept
    exact in the JSON) is NaN, unknown, instead of an overflow warning and an infinity."""
    arr = np.array(rows, dtype=np.float64).reshape(len(rows), width)
    arr[np.abs(arr) > _F32_MAX] = np.nan
    return arr.astype(np.float32)


def _ranges(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Inclusive first/last row per image, -1 for an image with none."""
    last = np.cumsum(counts) - 1
    first = last - counts + 1
    empty = counts == 0
    return np.where(empty, -1, first).astype(np.int64), np.where(empty, -1, last).astype(np.int64)


def sgg_arrays(vg: VGExport, label_idx: dict[str, int], predicate_idx: dict[str, int],
               split: np.ndarray) -> dict[str, np.ndarray]:
    """The h5 datasets, built column-wise from the export's records."""
    records = vg.records
    n_boxes = np.array([len(r.labels) for r in records], dtype=np.int64)
    n_rels = np.array([len(r.pairs) for r in records], dtype=np.int64)
    n = int(n_boxes.sum())
    xywh = np.array([b for r in records for b in r.boxes], dtype=np.float64).reshape(n, 4)
    long_side = np.array([max(r.width, r.height) for r in records], dtype=np.float64)
    per_box = np.repeat(long_side, n_boxes)
    first_box, last_box = _ranges(n_boxes)
    first_rel, last_rel = _ranges(n_rels)
    pairs = np.array([p for r in records for p in r.pairs], dtype=np.int64).reshape(-1, 2)
    pairs += np.repeat(np.cumsum(n_boxes) - n_boxes, n_rels)[:, None]
    robots = [r.robot[:3] if r.robot else (np.nan,) * 3 for r in records]
    return {
        "labels": np.array([label_idx[x] for x in vg.labels()], dtype=np.int64).reshape(n, 1),
        "boxes_1024": _scaled(xywh, 1024 / per_box),
        "boxes_512": _scaled(xywh, 512 / per_box),
        "attributes": np.zeros((n, 10), dtype=np.int64),
        "img_to_first_box": first_box,
        "img_to_last_box": last_box,
        "relationships": pairs,
        "predicates": np.array([predicate_idx[p] for p in vg.predicates()],
                               dtype=np.int64).reshape(len(pairs), 1),
        "img_to_first_rel": first_rel,
        "img_to_last_rel": last_rel,
        "split": np.asarray(split, dtype=np.int32),
        "robot_positions": _float32(robots, 3),
        "robot_pixels": _float32([d.get("robot_pixel") or (np.nan, np.nan)
                                  for d in vg.image_data], 2),
    }


def sgg_dicts(vg: VGExport, label_idx: dict[str, int],
              predicate_idx: dict[str, int]) -> dict[str, Any]:
    objects = Counter(vg.labels())
    predicates = Counter(vg.predicates())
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
