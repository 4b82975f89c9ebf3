"""``export coco``: a folder's annotations, read as the window reads them, into one COCO
instances file (written atomically; an unreadable annotation is skipped and named). With a pose
track, an image whose file holds no robot position gets the synced one, by the same rule as
``export vg`` and the window (``sync.sync_images``)."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

from .atomic import atomic_write_text
from .dataset_listing import DatasetFiles
from .errors import AnnotationFileError
from .formats.coco import coco_document
from .model import ImageAnnotation, LabelSet
from .pose_track import PoseTrack
from .sync import DEFAULT_TOLERANCE_MS, sync_images


@dataclass
class CocoPoses:
    """Where the robot positions of images without one come from, and the sync rule."""

    track: PoseTrack
    tolerance_ms: float = DEFAULT_TOLERANCE_MS
    offset_ms: float = 0.0
    interpolate: bool = False
    max_gap_ms: float | None = None


@dataclass
class CocoSummary:
    images: int = 0
    boxes: int = 0
    relations: int = 0
    skipped: list[str] = field(default_factory=list)
    left_out: int = 0  # images without an annotation file, not asked for
    positioned: int = 0  # images exported with a robot position
    from_poses: int = 0  # of those, positions synced from the pose track


def export_coco(dataset: DatasetFiles, out: str, labels: LabelSet,
                include_unlabelled: bool = False, only_verified: bool = False,
                poses: CocoPoses | None = None) -> CocoSummary:
    """Write ``out``; images in the folder's natural order, so ids are stable across runs."""
    summary = CocoSummary()
    anns: list[ImageAnnotation] = []
    synced = None
    if poses is not None:
        synced, _known = sync_images(dataset.images, poses.track, None, poses.tolerance_ms,
                                     poses.offset_ms, poses.interpolate, poses.max_gap_ms)
    for i, name in enumerate(dataset.images):
        try:
            ann, _path = DatasetFiles.load(dataset, name)
        except AnnotationFileError as exc:
            summary.skipped.append(str(exc))
            continue
        if ann is None and include_unlabelled and not only_verified:
            ann = dataset.new_annotation(name)
        if ann is None or (only_verified and not ann.verified):
            summary.left_out += 1
            continue
        ann.filename = name  # relative to the image folder, as COCO's file_name is
        if ann.robot_position is None and synced is not None and poses is not None:
            ann.robot_position = synced.position(i, poses.track.frame_id)
            summary.from_poses += ann.robot_position is not None
        summary.positioned += ann.robot_position is not None
        anns.append(ann)
    doc = coco_document(anns, labels.classes, labels.predicates)
    atomic_write_text(out, json.dumps(doc, ensure_ascii=False))
    summary.images = len(anns)
    summary.boxes = len(doc["annotations"])
    summary.relations = len(doc["relationships"])
    return summary


def coco_target_ok(out: str) -> str | None:
    """Why ``out`` cannot be the export file (a folder), else None."""
    return "is a folder, expected a .json file" if os.path.isdir(out) else None


def coco_target_is_input(out: str, dataset: DatasetFiles, poses: str | None) -> str | None:
    """Why ``out`` would replace one of the export's own inputs (the pose file, an image's
    annotation file), even with --overwrite; None when it is none of them."""
    real = os.path.realpath(out)
    if poses and os.path.exists(poses) and real == os.path.realpath(poses):
        return "is the --poses file; name another export file"
    stem = os.path.splitext(os.path.basename(out))[0]
    for name in dataset.images:
        if os.path.splitext(name)[0] == stem and any(
                os.path.realpath(p) == real for p in dataset.candidates(name)):
            return f"is where {name}'s annotation is read from; name another export file"
    return None
