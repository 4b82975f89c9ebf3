"""``export coco``: a folder's annotations, read as the window reads them, into one COCO
instances file (written atomically; an unreadable annotation is skipped and named)."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field

from .atomic import atomic_write_text
from .dataset_listing import DatasetFiles
from .errors import AnnotationFileError
from .formats.coco import coco_document
from .model import ImageAnnotation, LabelSet


@dataclass
class CocoSummary:
    images: int = 0
    boxes: int = 0
    relations: int = 0
    skipped: list[str] = field(default_factory=list)
    left_out: int = 0  # images without an annotation file, not asked for


def export_coco(dataset: DatasetFiles, out: str, labels: LabelSet,
                include_unlabelled: bool = False, only_verified: bool = False) -> CocoSummary:
    """Write ``out``; images in the folder's natural order, so ids are stable across runs."""
    summary = CocoSummary()
    anns: list[ImageAnnotation] = []
    for name in dataset.images:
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
