"""A folder of images with their annotation files: the names the rest of the code imports.

The work is split by job: ``dataset_listing`` (listing, lookup, status, loading: always from the
disk as it is now), ``dataset_saving`` (``Dataset``: saves checked and replaced in one locked
step, every version kept in the history), ``reference_entries`` (writing one image's entry of a
reference JSON file) and ``dataset_workers`` (what worker processes read, with the same
settings as this process).
"""

from __future__ import annotations

from .dataset_listing import (
    FOLDER_FORMATS,
    PROPAGATED_TAG,
    SAVE_FORMATS,
    DatasetFiles,
    FileInfo,
    Status,
    content_counts,
    file_info,
    list_images,
    load_annotation,
    natural_key,
    parse_annotation_bytes,
)
from .dataset_saving import Dataset
from .dataset_workers import (
    init_worker_process,
    load_batch,
    review_batch,
    vg_record_of_voc,
    worker_initargs,
)
from .locked_write import UNCHECKED, FileStamp, replace_annotation
from .reference_entries import (
    reference_bytes,
    reference_losses,
    rounding_notes,
    write_reference_copy,
    write_reference_entry,
)

__all__ = [
    "FOLDER_FORMATS", "PROPAGATED_TAG", "SAVE_FORMATS", "UNCHECKED", "Dataset", "DatasetFiles",
    "FileInfo", "FileStamp", "Status", "content_counts", "file_info", "init_worker_process",
    "list_images", "load_annotation", "load_batch", "natural_key", "parse_annotation_bytes",
    "reference_bytes", "reference_losses", "replace_annotation", "review_batch",
    "rounding_notes", "vg_record_of_voc", "worker_initargs", "write_reference_copy",
    "write_reference_entry",
]
