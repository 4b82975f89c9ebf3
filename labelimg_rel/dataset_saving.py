"""Saving a dataset's annotations: conflict checks, the write lock and the history.

``Dataset.load`` remembers what the image's save target was (``stamps``: taken from the bytes
it parsed); ``Dataset.save`` replaces the target only if it still is that, checked and replaced
in one locked step (``locked_write.replace_annotation``), and raises ConflictError otherwise,
including when a file appeared for an image that had none when it was opened. Every version
written, and every version replaced that the history did not hold yet, is kept
(``history.py``), named with ``writer`` ("window" by default; the commands set theirs).

A folder the window saves as YOLO writes LabelImg's ``.txt`` and ``classes.txt``
(``yolo_folder.save_yolo``): what YOLO cannot hold is kept in the history as the image's
``.xml``, and said on every such save (``new_warnings``).
"""

from __future__ import annotations

import bisect
import os
from collections.abc import Iterable

from .dataset_listing import DatasetFiles, natural_key
from .errors import AnnotationFileError, RefusedError
from .formats.voc import voc_file_bytes
from .images import is_image_name
from .locked_write import UNCHECKED, FileStamp, _Unchecked, replace_annotation
from .model import ImageAnnotation
from .reference_entries import reference_bytes, reference_losses, rounding_notes
from .yolo_folder import kept_as, save_yolo, yolo_save_losses


def write_annotation(path: str, ann: ImageAnnotation, writer: str,
                     expected: FileStamp | None | _Unchecked = UNCHECKED,
                     whole_file: bool = False) -> FileStamp:
    """Write ``ann`` to ``path`` in the format its extension names, through the locked,
    history-keeping path (``expected``: see replace_annotation). A ``.json`` gets this image's
    entry replaced among the file's others, or (``whole_file``) holds this image alone."""
    path = os.fspath(path)
    counts = (len(ann.boxes), len(ann.relations))
    if path.lower().endswith(".json"):
        return replace_annotation(
            path, lambda old: reference_bytes(None if whole_file else old, ann, path),
            expected, writer, counts)
    return replace_annotation(path, voc_file_bytes(ann, path), expected, writer, counts)


class Dataset(DatasetFiles):
    """Image folder + optional save dir, with saves that never replace an unseen version."""

    def __init__(self, image_dir: str | os.PathLike[str],
                 save_dir: str | os.PathLike[str] | None = None,
                 save_format: str = "voc", writer: str = "window") -> None:
        super().__init__(image_dir, save_dir, save_format)
        self.writer = writer  # who the history says wrote what this dataset saves
        self._warned: set[str] = set()  # images whose reference-format losses were reported
        self.stamps: dict[str, FileStamp | None] = {}  # image name -> save target when loaded

    def load(self, name: str, problems: list[tuple[str, str]] | None = None,
             remember: bool = True) -> tuple[ImageAnnotation | None, str | None]:
        """The image's annotation (or None) and the file it came from; ``remember`` keeps the
        save target's stamp for ``save`` (readers that never save pass False).

        Raises AnnotationFileError when that file exists but cannot be read, so callers can show
        the reason and keep the file untouched (the stamp is still remembered: a save over
        the unreadable file is a conflict unless forced).
        """
        try:
            ann, path, stamp = self.read_annotation(name, problems, ahead=remember)
        except AnnotationFileError:
            if remember:
                try:
                    self.stamps[name] = FileStamp.of(self.save_path(name))
                except AnnotationFileError:
                    self.stamps.pop(name, None)
            raise
        if remember:
            self.stamps[name] = stamp
        return ann, path

    def add_images(self, names: Iterable[str]) -> list[str]:
        """Images that appeared in the folder since it was listed, put where a new listing
        would put them (natural order); returns those new to the list, in that order."""
        have = set(self.images)
        new = sorted({n for n in names if n not in have and is_image_name(n)}, key=natural_key)
        for name in new:
            bisect.insort(self.images, name, key=natural_key)
        return new

    def changed_on_disk(self, name: str) -> bool:
        """True when the save target differs from what ``load`` saw (content, not just mtime)."""
        path = self.save_path(name)
        if name not in self.stamps:
            return os.path.lexists(path)
        before, now = self.stamps[name], FileStamp.of(path)
        if before is None or now is None:
            return before is not now
        return not before.same_content(now)

    def save(self, name: str, ann: ImageAnnotation, force: bool = False,
             writer: str | None = None) -> str:
        """Write the image's file; ConflictError when it is not what ``load`` read (changed,
        created or deleted since), unless ``force`` (the user chose to keep their version:
        what it replaces is still kept in the history). Returns the path written."""
        path = self.save_path(name)
        expected = UNCHECKED if force else self.stamps.get(name)
        if self.save_format == "reference":
            self._refuse_hiding_xml(name)
        if self.save_format == "yolo":
            self.stamps[name] = save_yolo(path, ann, expected, writer or self.writer,
                                          self.image_dir)
        else:
            self.stamps[name] = write_annotation(path, ann, writer or self.writer, expected)
        return path

    def _refuse_hiding_xml(self, name: str) -> None:
        stem = os.path.splitext(name)[0] + ".xml"
        for folder in dict.fromkeys((self.save_dir, self.image_dir)):
            xml = os.path.join(folder, stem)
            if os.path.lexists(xml):
                raise RefusedError(xml, "exists and would hide the reference JSON (the reference "
                                        "tool reads the XML first); rename or remove it, or save "
                                        "as VOC")

    def new_warnings(self, name: str, ann: ImageAnnotation) -> list[str]:
        """What saving ``ann`` lost or rounded, said once per image: in the reference format
        what the JSON cannot hold, in VOC the reference file's fractions rounded to pixels.
        In YOLO, on every save: what the ``.txt`` could not hold and where it was kept."""
        if self.save_format == "yolo":
            return self._yolo_warnings(name, ann)
        if name in self._warned:
            return []
        if self.save_format == "reference":
            losses = reference_losses(ann) + rounding_notes(ann, "reference")
        else:
            losses = rounding_notes(ann, "voc")
        if losses:
            self._warned.add(name)
        return losses

    def _yolo_warnings(self, name: str, ann: ImageAnnotation) -> list[str]:
        losses = yolo_save_losses(ann)
        if not losses:
            return []
        kept = os.path.basename(kept_as(self.save_path(name)))
        return [*losses, f"kept in the history as {kept}"]
