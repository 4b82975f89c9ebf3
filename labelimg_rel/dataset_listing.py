"""A folder of images with their annotation files: listing, lookup, status, loading.

Our VOC file wins over a reference JSON file for the same image (the JSON wins in a folder that
saves in the reference format), and the save dir wins over the image's own folder, so a reviewed
file shadows the original labels without touching them.

The disk is shared (a colleague's window, ``propagate``, a script, LabelImg), so nothing here
answers from an old picture of the folder: every lookup of one image stats its candidate names
at that moment (``annotation_path``), and ``load`` takes the save target's stamp from the very
bytes it parses, so the stamp a later save checks is of exactly what was shown.
"""

from __future__ import annotations

import enum
import os
import re
import threading
from dataclasses import dataclass

from .annotation_bytes import content_counts, load_annotation, parse_annotation_bytes
from .errors import AnnotationFileError, NoEntryError, not_a_folder
from .folder_state import FileStamp, read_current
from .formats.common import read_file_bytes
from .formats.voc import parse_xml_bytes
from .formats.yolo import CLASSES_FILE
from .images import image_size, is_image_name
from .model import ImageAnnotation, LabelSet
from .review import review

_DIGITS = re.compile(r"(\d+)")
SAVE_FORMATS = ("voc", "reference")  # what the commands write (--format)
# The window may also save a folder in YOLO (boxes only: see yolo_folder.save_yolo).
FOLDER_FORMATS = (*SAVE_FORMATS, "yolo")
SAVE_EXTENSIONS = {"voc": ".xml", "reference": ".json", "yolo": ".txt"}
PROPAGATED_TAG = "propagated_from"  # the note `propagate` leaves in the files it writes
__all__ = ["FOLDER_FORMATS", "PROPAGATED_TAG", "SAVE_FORMATS", "DatasetFiles", "FileInfo", "Status",
           "content_counts", "file_info", "list_images", "load_annotation", "natural_key",
           "parse_annotation_bytes"]


def natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    """Sort key putting ``img2`` before ``img10``; digit runs compare as numbers."""
    parts = _DIGITS.split(name.lower())
    return tuple((1, int(p)) if i % 2 else (0, p) for i, p in enumerate(parts))


def list_images(folder: str | os.PathLike[str]) -> list[str]:
    """Image file names (not paths) in ``folder``, naturally sorted; one scandir, no stat."""
    folder = os.fspath(folder)
    if not os.path.isdir(folder):
        raise AnnotationFileError(folder, not_a_folder(folder))
    try:
        with os.scandir(folder) as it:
            names = [e.name for e in it
                     if is_image_name(e.name) and not e.name.startswith(".") and _is_file(e)]
    except OSError as exc:
        raise AnnotationFileError(folder, f"cannot list: {exc.strerror or exc}") from exc
    names.sort(key=natural_key)
    return names


def _is_file(entry: os.DirEntry[str]) -> bool:
    """A regular file (through links); a symlink loop or unreadable entry is no image."""
    try:
        return entry.is_file()
    except OSError:  # ELOOP from a symlink loop, EACCES, ...
        return False


class Status(enum.Enum):
    NONE = "unlabelled"
    ANNOTATED = "labelled"
    VERIFIED = "verified"
    UNREADABLE = "unreadable"


@dataclass
class FileInfo:
    status: Status
    boxes: int = 0
    relations: int = 0
    flagged: int = 0
    annotation_path: str | None = None
    error: str | None = None
    issues: int = 0
    propagated: bool = False  # written by propagate, not yet verified by a person
    note: str | None = None  # e.g. a reference JSON that holds only other images' entries


def file_info(ann: ImageAnnotation | None, path: str | None,
              labels: LabelSet | None = None) -> FileInfo:
    """Status and counts; with ``labels`` also the number of review issues."""
    if ann is None or (ann.is_empty() and not ann.verified):
        return FileInfo(Status.NONE, annotation_path=path)
    flagged = sum(1 for r in ann.relations.values() if r.flag) + len(ann.unresolved)
    propagated = not ann.verified and any(x.lstrip().startswith(f"<{PROPAGATED_TAG}")
                                          for x in ann.extra_xml)
    return FileInfo(Status.VERIFIED if ann.verified else Status.ANNOTATED, len(ann.boxes),
                    len(ann.relations), flagged, path,
                    issues=len(review(ann, labels)) if labels is not None else 0,
                    propagated=propagated)


AHEAD_KEPT = 8  # annotations parsed ahead and not yet opened (the neighbours of a few frames)


class DatasetFiles:
    """Image folder + optional save dir, read side. Paths are resolved here so the GUI and CLI
    agree; ``Dataset`` (dataset_saving.py) adds the locked, history-keeping save."""

    def __init__(self, image_dir: str | os.PathLike[str],
                 save_dir: str | os.PathLike[str] | None = None,
                 save_format: str = "voc") -> None:
        if save_format not in FOLDER_FORMATS:
            raise ValueError(f"save format must be one of {FOLDER_FORMATS}")
        self.image_dir = os.fspath(image_dir)
        self.save_dir = os.fspath(save_dir) if save_dir else self.image_dir
        self.save_format = save_format
        self.images: list[str] = list_images(self.image_dir)
        self.notes: dict[str, str] = {}  # image -> what its last load noticed (no entry, ...)
        # image -> what its file holds that its last load did not read (labelme polygons...)
        self.not_read: dict[str, list[str]] = {}
        # image -> (bytes, annotation, skipped) parsed ahead by a prefetch (parse_ahead)
        self._ahead: dict[str, tuple[bytes, ImageAnnotation, list[str]]] = {}
        self._ahead_lock = threading.Lock()  # the prefetch's thread adds, the reader takes

    def __len__(self) -> int:
        return len(self.images)

    def image_path(self, name: str) -> str:
        return os.path.join(self.image_dir, name)

    def save_path(self, name: str) -> str:
        """Where this image's annotation is written (VOC ``.xml``, reference ``.json`` or, in
        a folder the window saves as YOLO, LabelImg's ``.txt``)."""
        ext = SAVE_EXTENSIONS[self.save_format]
        return os.path.join(self.save_dir, os.path.splitext(name)[0] + ext)

    def refresh(self) -> None:
        """Nothing is cached any more (every lookup stats the disk); kept for old callers."""

    def candidates(self, name: str) -> list[str]:
        """The files that may hold this image's annotation, best first; the save target is
        always first, so a save is what the next load shows."""
        stem = os.path.splitext(name)[0]
        dirs = list(dict.fromkeys((self.save_dir, self.image_dir)))
        exts = (".json", ".xml") if self.save_format == "reference" else (".xml", ".json")
        # LabelImg's YOLO files last (read only when no VOC or reference file exists), and
        # only in a folder with its classes.txt: a stray notes .txt is no annotation.
        yolo = [os.path.join(folder, stem + ".txt") for folder in dirs
                if os.path.isfile(os.path.join(folder, CLASSES_FILE))]
        found = [os.path.join(folder, stem + ext) for ext in exts for folder in dirs] + yolo
        if self.save_format == "yolo":  # its target first (it needs no classes.txt yet)
            target = self.save_path(name)
            found = [target] + [p for p in found if p != target]
        return found

    def annotation_path(self, name: str) -> str | None:
        """The image's annotation file as the disk is now (one stat per candidate)."""
        for path in self.candidates(name):
            if os.path.lexists(path):
                return path
        return None

    def parse_ahead(self, name: str) -> None:
        """Read and parse ``name``'s save target now (a window's prefetch, off its GUI thread,
        ~1 ms a file): its next ``read_annotation`` takes this parse only if the file still
        holds the same bytes, so an outside write in between is read as usual."""
        target = self.save_path(name)
        skipped: list[str] = []
        try:
            found = read_current(target)
            if found is None:
                return
            ann = parse_annotation_bytes(found[0], target, [self.image_dir], name, None,
                                         skipped)
        except (AnnotationFileError, NoEntryError, OSError):
            return  # read_annotation reads it again, and says what is wrong
        with self._ahead_lock:
            self._ahead[name] = (found[0], ann, skipped)
            while len(self._ahead) > AHEAD_KEPT:
                self._ahead.pop(next(iter(self._ahead)))

    def read_annotation(self, name: str, problems: list[tuple[str, str]] | None = None,
                        ahead: bool = False
                        ) -> tuple[ImageAnnotation | None, str | None, FileStamp | None]:
        """(annotation or None, the file it came from, the save target's stamp), the stamp
        taken from the bytes parsed when the save target is the file read. Raises
        AnnotationFileError when the file exists but cannot be read; a reference JSON with
        no entry for the image is (None, its path) with a note (``notes``, ``problems``); what
        the file holds that is no box (labelme's polygons) is named in ``not_read``.
        ``ahead``: take the parse_ahead of these same bytes (the window opening the image)."""
        self.notes.pop(name, None)
        self.not_read.pop(name, None)
        target = self.save_path(name)
        found = read_current(target)
        if found is not None:
            path, data = target, found[0]
        else:
            other = next((p for p in self.candidates(name)[1:] if os.path.lexists(p)), None)
            if other is None:
                return None, None, None
            path, data = other, read_file_bytes(other)
        stamp = None if found is None else found[1]
        skipped: list[str] = []
        parsed = None
        if ahead and problems is None:  # the opening reader's: the file list's scan leaves it
            with self._ahead_lock:
                parsed = self._ahead.pop(name, None)
        try:
            if parsed is not None and found is not None and parsed[0] == data:
                ann, skipped = parsed[1], parsed[2]  # the same bytes, parsed ahead
            else:
                ann = parse_annotation_bytes(data, path, [self.image_dir], name, problems,
                                             skipped)
        except NoEntryError as exc:
            self.notes[name] = exc.reason
            if problems is not None:
                problems.append(("no_entry", exc.reason))
            return None, path, stamp
        if skipped:
            self.not_read[name] = skipped
        return ann, path, stamp

    def load(self, name: str, problems: list[tuple[str, str]] | None = None,
             remember: bool = True) -> tuple[ImageAnnotation | None, str | None]:
        """The image's annotation (or None) and the file it came from (``remember``: see
        Dataset.load)."""
        ann, path, _stamp = self.read_annotation(name, problems)
        return ann, path

    def new_annotation(self, name: str) -> ImageAnnotation:
        width, height = image_size(self.image_path(name))
        return ImageAnnotation(filename=name, width=width, height=height,
                               folder=os.path.basename(os.path.abspath(self.image_dir)),
                               path=os.path.abspath(self.image_path(name)))

    def quick_info(self, name: str) -> FileInfo:
        """Status and counts from a bare parse (no model, no review): the fast first pass of
        the file list. ``info`` is the full reading and may still find a file unreadable."""
        path = self.annotation_path(name)
        if path is None:
            return FileInfo(Status.NONE)
        if not path.endswith(".xml"):
            return self.info(name)
        try:
            root = parse_xml_bytes(read_file_bytes(path), path)
        except AnnotationFileError as exc:
            return FileInfo(Status.UNREADABLE, annotation_path=path, error=exc.reason)
        tags = [child.tag for child in root]  # one pass; findall() goes through ElementPath
        if root.tag != "annotation" or "size" not in tags:
            return FileInfo(Status.UNREADABLE, annotation_path=path,
                            error="not a VOC annotation with a <size>")
        boxes, rels = tags.count("object"), tags.count("relation")
        verified = root.get("verified", "no").lower() == "yes"
        if not boxes and not rels and not verified:
            return FileInfo(Status.NONE, annotation_path=path)
        return FileInfo(Status.VERIFIED if verified else Status.ANNOTATED, boxes, rels,
                        annotation_path=path,
                        propagated=not verified and PROPAGATED_TAG in tags)

    def info(self, name: str, labels: LabelSet | None = None) -> FileInfo:
        try:
            ann, path = DatasetFiles.load(self, name)
        except AnnotationFileError as exc:
            return FileInfo(Status.UNREADABLE, annotation_path=exc.path, error=exc.reason)
        out = file_info(ann, path, labels)
        out.note = self.notes.get(name)
        return out
