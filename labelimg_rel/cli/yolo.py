"""``convert --from yolo`` / ``--to yolo``: the YOLO side of convert (the class list read or
written once for the folder, and what YOLO cannot hold said per file, never dropped silently)."""

from __future__ import annotations

import argparse
import os

from ..errors import AnnotationFileError
from ..formats.yolo import CLASSES_FILE, read_classes, yolo_losses
from ..locked_write import UNCHECKED
from ..model import ImageAnnotation
from ..yolo_folder import class_list, load_yolo, write_classes, write_yolo, yolo_files
from .common import CliError, existing_file

YOLO = "yolo"
__all__ = ["YOLO", "YoloTarget", "load_yolo", "yolo_source", "yolo_target"]


def yolo_source(folder: str, classes_file: str | None) -> tuple[list[str], list[str]]:
    """The YOLO files of ``folder`` and their class names (exit 2 when there are none)."""
    if not os.path.isdir(folder):
        raise CliError(f"{folder}: source folder not found")
    existing_file(classes_file, "--classes")
    try:
        return yolo_files(folder), class_list(folder, classes_file)
    except AnnotationFileError as exc:
        raise CliError(str(exc)) from None


class YoloTarget:
    """The output folder's YOLO files and its ``classes.txt``, written last (once every file
    is, so its index order covers every label written)."""

    def __init__(self, out: str, classes: list[str]) -> None:
        self.out, self.classes = out, classes
        self.classes_path = os.path.join(out, CLASSES_FILE)

    def write(self, target: str, ann: ImageAnnotation, overwrite: bool) -> None:
        os.makedirs(self.out, exist_ok=True)
        write_yolo(target, ann, self.classes, "convert", UNCHECKED if overwrite else None)
        losses = yolo_losses(ann)
        if losses:
            print(f"note: {target}: not held by YOLO: {', '.join(losses)}")

    def finish(self) -> None:
        """``classes.txt``; the summary line counts the relations not kept (the source files
        keep them)."""
        write_classes(self.out, self.classes)


def yolo_target(a: argparse.Namespace, source_classes: list[str] | None) -> YoloTarget | None:
    """The YOLO output of ``a`` (None when converting to another format). The class order is
    ``--classes``, else the YOLO source's, else first use; new labels are appended."""
    if a.to != YOLO:
        return None
    classes = list(source_classes or [])
    if a.classes and source_classes is None:
        existing_file(a.classes, "--classes")
        try:
            classes = read_classes(a.classes)
        except AnnotationFileError as exc:
            raise CliError(str(exc)) from None
    return YoloTarget(a.out, classes)
