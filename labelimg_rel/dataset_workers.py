"""The dataset as worker processes see it: one reader for every export and review size.

Big exports (``export.PARALLEL_MIN`` images) and the file list's full review read files in
worker processes. Each worker rebuilds the dataset from ``worker_initargs(dataset, labels)``:
the same folders, save format and label sets as the process that started it, so a worker reads
the same file for an image as the in-process path (in a reference-format folder the JSON, not
the XML beside it).

A VOC file that repeats an identical relation is not refused by the export: the repeat is
dropped, the frame stays, and a note says ``duplicate relation ... kept once``.
"""

from __future__ import annotations

from typing import Any

from .dataset_listing import DatasetFiles, FileInfo
from .errors import AnnotationFileError
from .formats.common import read_file_bytes
from .formats.vg import VGRecord, vg_record
from .formats.vg_from_voc import voc_vg_record
from .formats.voc import parse_voc
from .model import LabelSet

_CHILD_DATASET: tuple[DatasetFiles, LabelSet | None] | None = None

# (the ImageAnnotation, or with ``vg`` the VGRecord, or None; error or None; notes), per image
Loaded = tuple[Any, str | None, tuple[str, ...]]


def worker_initargs(dataset: DatasetFiles, labels: LabelSet | None
                    ) -> tuple[str, str, LabelSet | None, str]:
    """``initargs`` for ``init_worker_process``: everything that decides what a worker reads."""
    return (dataset.image_dir, dataset.save_dir, labels, dataset.save_format)


def init_worker_process(image_dir: str, save_dir: str, labels: LabelSet | None,
                        save_format: str = "voc") -> None:
    """Worker-process initializer: build the dataset once, not once per batch (pass
    ``worker_initargs(dataset, labels)``, so the save format is never forgotten)."""
    global _CHILD_DATASET
    _CHILD_DATASET = (DatasetFiles(image_dir, save_dir, save_format), labels)


def review_batch(names: list[str]) -> list[FileInfo]:
    """Full readings of ``names`` in a worker process set up by init_worker_process."""
    assert _CHILD_DATASET is not None
    dataset, labels = _CHILD_DATASET
    return [dataset.info(n, labels) for n in names]


def vg_record_of_voc(data: bytes, path: str) -> tuple[VGRecord, tuple[str, ...]]:
    """The VG record of a VOC file and its notes: a repeated identical relation is kept once
    (noted) instead of refusing the frame; any other fault refuses it as the reader does."""
    try:
        return voc_vg_record(data, path), ()
    except AnnotationFileError as strict:
        problems: list[tuple[str, str]] = []
        try:
            ann = parse_voc(data, path, problems)
        except AnnotationFileError:
            raise strict from None
        if not problems or any(kind != "duplicate" for kind, _ in problems):
            raise strict from None
        return (vg_record(ann, [r.key for r in ann.relations.values()]),
                tuple(f"{path}: {message}" for _, message in problems))


def load_batch(names: list[str], vg: bool = False, dataset: DatasetFiles | None = None
               ) -> list[Loaded]:
    """(annotation or None, error or None, notes) per name, in a worker set up by
    init_worker_process (or with ``dataset``, here). With ``vg`` a VGRecord instead of the
    annotation: VOC files are read by voc_vg_record (straight from the tree, the reader's
    verdicts, no model) and encoded in the worker, so only compact text crosses the process
    boundary."""
    if dataset is None:
        assert _CHILD_DATASET is not None
        dataset = _CHILD_DATASET[0]
    out: list[Loaded] = []
    for name in names:
        try:
            if not vg:
                out.append((DatasetFiles.load(dataset, name)[0], None, ()))
                continue
            path = dataset.annotation_path(name)
            if path is None:
                out.append((None, None, ()))
            elif path.lower().endswith(".xml"):
                rec, notes = vg_record_of_voc(read_file_bytes(path), path)
                out.append((rec, None, notes))
            else:
                ann, _path = DatasetFiles.load(dataset, name)
                if ann is None:
                    out.append((None, None, tuple(filter(None, [dataset.notes.get(name)]))))
                else:
                    out.append((vg_record(ann, [r.key for r in ann.relations.values()]), None,
                                ()))
        except AnnotationFileError as exc:
            out.append((None, str(exc), ()))
    return out


def worker_dataset() -> DatasetFiles:
    """The dataset of a worker process set up by init_worker_process."""
    assert _CHILD_DATASET is not None
    return _CHILD_DATASET[0]
