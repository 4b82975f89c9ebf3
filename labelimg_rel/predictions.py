"""A scene-graph model's predictions for a folder of frames, in the folder's own terms.

Whatever the file (SGB's custom output, our prediction JSON, COCO detection results; see
``formats/predictions_files.py``), images are matched to the folder by base name, labels and
predicates are mapped by name onto the folder's label set (unknown ones are kept under their
own names and listed), and SGB's boxes, which live in its resized input (shorter side 600,
longer at most 1000), are mapped to each frame's pixels from the frame's real size.
"""

from __future__ import annotations

import gc
import os
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np

from .formats.predictions_files import LazyImage, RawFile, RawImage, read_prediction_file
from .model import LabelSet

SGB_MIN_SIZE, SGB_MAX_SIZE = 600, 1000  # SGB's INPUT.MIN_SIZE_TEST / MAX_SIZE_TEST


def sgb_input_size(width: int, height: int, min_size: int = SGB_MIN_SIZE,
                   max_size: int = SGB_MAX_SIZE) -> tuple[int, int]:
    """(width, height) of the image SGB's test transform feeds the model (its Resize rule)."""
    size = min_size
    short_side, long_side = float(min(width, height)), float(max(width, height))
    if long_side / short_side * size > max_size:
        size = int(round(max_size * short_side / long_side))
    if (width <= height and width == size) or (height <= width and height == size):
        return width, height
    if width < height:
        return size, int(size * height / width)
    return int(size * width / height), size


@contextmanager
def gc_paused() -> Iterator[None]:
    """No cyclic garbage collection while millions of parsed numbers are alive: the
    collector's passes over them tripled the time to read a 70 MB prediction file."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _norm(name: str) -> str:
    return " ".join(name.lower().replace("_", " ").split())


def map_names(names: list[str], known: list[str]) -> tuple[list[str], list[str]]:
    """Each name as the label set spells it (exact, else ignoring case, spaces and
    underscores); names the set lacks stay as they are and are returned as unknown."""
    by_norm: dict[str, str] = {}
    for k in known:
        by_norm.setdefault(_norm(k), k)
    known_set = set(known)
    out, unknown = [], []
    for n in names:
        if n in known_set:
            out.append(n)
        elif _norm(n) in by_norm:
            out.append(by_norm[_norm(n)])
        else:
            out.append(n)
            unknown.append(n)
    return out, unknown


@dataclass
class FramePrediction:
    """One frame's predictions in its pixels, names resolved (what the window and the
    disagreement list use)."""

    name: str
    boxes: np.ndarray  # (N, 4) float xyxy, frame pixels
    labels: list[str]
    scores: np.ndarray
    pairs: np.ndarray  # (R, 2)
    predicates: list[str]
    rel_scores: np.ndarray
    rel_all: np.ndarray | None  # (R, P) in PredictionSet.predicates order, NaN = not given

    def score_of(self, r: int, predicate: str, order: list[str]) -> float | None:
        """Relation ``r``'s score for ``predicate``: its full vector when there is one."""
        if self.rel_all is not None and predicate in order:
            v = float(self.rel_all[r, order.index(predicate)])
            return None if np.isnan(v) else v
        return float(self.rel_scores[r]) if self.predicates[r] == predicate else None


class FrameStore(Mapping[str, RawImage]):
    """A file's images by frame name, in the file's terms mapped to the folder's (``fix``).
    An image read lazily is converted, checked and fixed when first asked for; a bad one
    raises AnnotationFileError naming it (each time it is asked for)."""

    def __init__(self, fix: Callable[[RawImage], RawImage]) -> None:
        self._fix = fix
        self._frames: dict[str, RawImage | LazyImage] = {}

    def add(self, name: str, image: RawImage | LazyImage) -> None:
        self._frames[name] = self._fix(image) if isinstance(image, RawImage) else image

    def __getitem__(self, name: str) -> RawImage:
        image = self._frames[name]
        if isinstance(image, LazyImage):
            image = self._frames[name] = self._fix(image.load())
        return image

    def __contains__(self, name: object) -> bool:
        return name in self._frames

    def __iter__(self) -> Iterator[str]:
        return iter(self._frames)

    def __len__(self) -> int:
        return len(self._frames)

    def pending(self) -> int:
        """How many images are not converted yet."""
        return sum(isinstance(im, LazyImage) for im in self._frames.values())


@dataclass
class PredictionSet:
    path: str
    fmt: str
    space: str  # "resized" (SGB) or "frame"
    classes: list[str]  # mapped names; RawImage.box_labels index these
    predicates: list[str]
    images: FrameStore  # by the frame's file name
    missing: list[str] = field(default_factory=list)  # named in the file, not in the folder
    unknown_classes: list[str] = field(default_factory=list)
    unknown_predicates: list[str] = field(default_factory=list)
    duplicates: int = 0  # entries naming an image already seen (the first one is kept)
    min_size: int = SGB_MIN_SIZE
    max_size: int = SGB_MAX_SIZE

    def __len__(self) -> int:
        return len(self.images)

    def frame_boxes(self, raw: RawImage, width: int, height: int) -> np.ndarray:
        """``raw``'s boxes in the frame's pixels (SGB's are scaled back per axis, as its
        BoxList.resize does, from the input size its transform gave this frame)."""
        if self.space != "resized" or not len(raw.boxes):
            return raw.boxes
        iw, ih = sgb_input_size(width, height, self.min_size, self.max_size)
        return raw.boxes * np.array([width / iw, height / ih, width / iw, height / ih])

    def frame(self, name: str, width: int, height: int) -> FramePrediction | None:
        raw = self.images.get(name)
        if raw is None:
            return None
        return FramePrediction(name, self.frame_boxes(raw, width, height),
                               [self.classes[i] for i in raw.box_labels], raw.box_scores,
                               raw.rel_pairs, [self.predicates[i] for i in raw.rel_labels],
                               raw.rel_scores, raw.rel_all)

    def summary(self) -> str:
        parts = [f"{len(self.images)} images ({self.fmt})"]
        if self.missing:
            more = f" (e.g. {', '.join(self.missing[:3])})"
            parts.append(f"{len(self.missing)} named but not in the folder{more}")
        if self.unknown_classes:
            parts.append(f"unknown labels kept: {', '.join(self.unknown_classes)}")
        if self.unknown_predicates:
            parts.append(f"unknown predicates kept: {', '.join(self.unknown_predicates)}")
        if self.duplicates:
            parts.append(f"{self.duplicates} repeated image entries ignored")
        return "; ".join(parts)


def load_predictions(path: str, folder_images: list[str], labels: LabelSet,
                     companion: str | None = None, min_size: int = SGB_MIN_SIZE,
                     max_size: int = SGB_MAX_SIZE, lazy: bool = False) -> PredictionSet:
    """Read ``path`` (any supported format) for a folder holding ``folder_images``;
    ``lazy``: SGB's images are converted when first asked for (the window's way)."""
    with gc_paused():
        raw = read_prediction_file(path, companion, lazy)
        return prediction_set(raw, path, folder_images, labels, min_size, max_size)


def prediction_set(raw: RawFile, path: str, folder_images: list[str], labels: LabelSet,
                   min_size: int = SGB_MIN_SIZE, max_size: int = SGB_MAX_SIZE) -> PredictionSet:
    classes, unknown_c = map_names(raw.classes, labels.classes)
    predicates, unknown_p = map_names(raw.predicates, labels.predicates)
    # Two file names may map onto one (e.g. "Left_of" and "left of"): merge their indices.
    classes_u = list(dict.fromkeys(classes))
    predicates_u = list(dict.fromkeys(predicates))
    c_map = np.array([classes_u.index(c) for c in classes], dtype=np.int64)
    p_map = np.array([predicates_u.index(p) for p in predicates], dtype=np.int64)
    merge_p = len(predicates_u) != len(predicates)

    def fix(im: RawImage) -> RawImage:
        if len(c_map) and len(im.box_labels):
            im.box_labels = c_map[im.box_labels]
        if len(p_map) and len(im.rel_labels):
            im.rel_labels = p_map[im.rel_labels]
        if merge_p and im.rel_all is not None:
            merged = np.full((len(im.rel_all), len(predicates_u)), np.nan)
            for j, target in enumerate(p_map):
                merged[:, target] = np.fmax(merged[:, target], im.rel_all[:, j])
            im.rel_all = merged
        return im

    in_folder = set(folder_images)
    images = FrameStore(fix)
    missing, duplicates = [], 0
    for im in raw.images:
        base = os.path.basename(im.file.replace("\\", "/"))
        if base not in in_folder:
            missing.append(base)
        elif base in images:
            duplicates += 1
        else:
            images.add(base, im)
    return PredictionSet(path, raw.fmt, raw.space, classes_u, predicates_u, images, missing,
                         list(dict.fromkeys(unknown_c)), list(dict.fromkeys(unknown_p)),
                         duplicates, min_size, max_size)
