"""A folder of images with their annotation files: listing, lookup, status, loading.

Our VOC file wins over a reference JSON file for the same image, and the save dir wins over the
image's own folder, so a reviewed file shadows the original labels without touching them.
"""

from __future__ import annotations

import enum
import hashlib
import json
import os
import re
import stat
from collections.abc import Sequence
from dataclasses import dataclass

from .atomic import atomic_write_text
from .errors import AnnotationFileError, ConflictError, RefusedError
from .formats.common import read_file_bytes
from .formats.createml_rel import read_createml_rel_single, to_createml_rel
from .formats.vg import VGRecord, vg_record
from .formats.vg_from_voc import voc_vg_record
from .formats.voc import parse_xml_bytes, read_voc, write_voc
from .images import image_size, is_image_name
from .limits import MAX_ANNOTATION_BYTES, size_text
from .model import ImageAnnotation, LabelSet
from .review import review

_DIGITS = re.compile(r"(\d+)")
SAVE_FORMATS = ("voc", "reference")
PROPAGATED_TAG = "propagated_from"  # the note `propagate` leaves in the files it writes


def natural_key(name: str) -> tuple[tuple[int, int | str], ...]:
    """Sort key putting ``img2`` before ``img10``; digit runs compare as numbers."""
    parts = _DIGITS.split(name.lower())
    return tuple((1, int(p)) if i % 2 else (0, p) for i, p in enumerate(parts))


def list_images(folder: str | os.PathLike[str]) -> list[str]:
    """Image file names (not paths) in ``folder``, naturally sorted; one scandir, no stat."""
    folder = os.fspath(folder)
    if not os.path.isdir(folder):
        raise AnnotationFileError(folder, "is not a folder")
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


@dataclass(frozen=True)
class FileStamp:
    """What a file was when we read it, so a save can tell whether someone else changed it."""

    mtime_ns: int
    size: int
    sha256: str

    @classmethod
    def of(cls, path: str) -> FileStamp | None:
        """The file's stamp, or None when there is no file."""
        try:
            st = os.stat(path)
            if not stat.S_ISREG(st.st_mode):  # a FIFO would block the open forever
                raise AnnotationFileError(path, "is not a regular file")
            if st.st_size > MAX_ANNOTATION_BYTES:  # refused by the readers too: never hashed
                raise AnnotationFileError(path, f"is {size_text(st.st_size)}, larger than the "
                                                f"{size_text(MAX_ANNOTATION_BYTES)} an "
                                                "annotation file may be; not read")
            with open(path, "rb") as fh:
                digest = hashlib.file_digest(fh, "sha256").hexdigest()
        except FileNotFoundError:
            return None
        except OSError as exc:
            raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
        return cls(st.st_mtime_ns, st.st_size, digest)

    def same_content(self, other: FileStamp | None) -> bool:
        return other is not None and (self.size, self.sha256) == (other.size, other.sha256)


class Dataset:
    """Image folder + optional save dir. Paths are resolved here so the GUI and CLI agree.

    ``load`` remembers what the image's save target was (``stamps``); ``save`` refuses with a
    ConflictError when the target changed since, so two annotators on one folder never silently
    overwrite each other.
    """

    def __init__(self, image_dir: str | os.PathLike[str],
                 save_dir: str | os.PathLike[str] | None = None,
                 save_format: str = "voc") -> None:
        if save_format not in SAVE_FORMATS:
            raise ValueError(f"save format must be one of {SAVE_FORMATS}")
        self.image_dir = os.fspath(image_dir)
        self.save_dir = os.fspath(save_dir) if save_dir else self.image_dir
        self.save_format = save_format
        self._warned: set[str] = set()  # images whose reference-format losses were reported
        self.images: list[str] = list_images(self.image_dir)
        self._listing: dict[str, set[str]] = {}  # folder -> file names, one scandir each
        self.stamps: dict[str, FileStamp | None] = {}  # image name -> save target when loaded

    def __len__(self) -> int:
        return len(self.images)

    def image_path(self, name: str) -> str:
        return os.path.join(self.image_dir, name)

    def save_path(self, name: str) -> str:
        """Where this image's annotation is written (VOC ``.xml`` or reference ``.json``)."""
        ext = ".json" if self.save_format == "reference" else ".xml"
        return os.path.join(self.save_dir, os.path.splitext(name)[0] + ext)

    def refresh(self) -> None:
        """Forget the cached folder listings, so files that other programs or annotators
        created since are found (before reloading an image from disk)."""
        self._listing.clear()

    def _names_in(self, folder: str) -> set[str]:
        names = self._listing.get(folder)
        if names is None:
            try:
                with os.scandir(folder) as it:
                    names = {e.name for e in it}
            except OSError:
                names = set()
            self._listing[folder] = names
        return names

    def annotation_path(self, name: str) -> str | None:
        stem = os.path.splitext(name)[0]
        dirs = list(dict.fromkeys((self.save_dir, self.image_dir)))
        # The file this folder saves in wins, so a save is what the next load shows.
        for ext in (".json", ".xml") if self.save_format == "reference" else (".xml", ".json"):
            for folder in dirs:
                if stem + ext in self._names_in(folder):
                    return os.path.join(folder, stem + ext)
        return None

    def load(self, name: str, problems: list[tuple[str, str]] | None = None,
             remember: bool = True) -> tuple[ImageAnnotation | None, str | None]:
        """The image's annotation (or None) and the file it came from; ``remember`` keeps the
        save target's stamp for ``save`` (readers that never save pass False).

        Raises AnnotationFileError when that file exists but cannot be read, so callers can show
        the reason and keep the file untouched.
        """
        if remember:
            self.stamps[name] = FileStamp.of(self.save_path(name))
        path = self.annotation_path(name)
        if path is None:
            return None, None
        return load_annotation(path, [self.image_dir], problems), path

    def changed_on_disk(self, name: str) -> bool:
        """True when the save target differs from what ``load`` saw (content, not just mtime)."""
        path = self.save_path(name)
        if name not in self.stamps:
            return os.path.exists(path)
        before, now = self.stamps[name], FileStamp.of(path)
        if before is None or now is None:
            return before is not now
        return before != now and not before.same_content(now)

    def new_annotation(self, name: str) -> ImageAnnotation:
        width, height = image_size(self.image_path(name))
        return ImageAnnotation(filename=name, width=width, height=height,
                               folder=os.path.basename(os.path.abspath(self.image_dir)),
                               path=os.path.abspath(self.image_path(name)))

    def save(self, name: str, ann: ImageAnnotation, force: bool = False) -> str:
        """Write the image's VOC file; ConflictError when it changed since ``load`` unless
        ``force`` (the user chose to keep their version)."""
        path = self.save_path(name)
        if not force and self.changed_on_disk(name):
            raise ConflictError(path, "changed on disk since it was opened (another program or "
                                      "annotator saved it); not overwritten")
        if self.save_format == "reference":
            self._refuse_hiding_xml(name)
            write_reference_entry(path, ann)
        else:
            write_voc(ann, path)
        self.stamps[name] = FileStamp.of(path)
        self._names_in(self.save_dir).add(os.path.basename(path))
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
        """What saving ``ann`` in the reference format loses, said once per image."""
        if self.save_format != "reference" or name in self._warned:
            return []
        losses = reference_losses(ann)
        if losses:
            self._warned.add(name)
        return losses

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
            ann, path = self.load(name, remember=False)
        except AnnotationFileError as exc:
            return FileInfo(Status.UNREADABLE, annotation_path=exc.path, error=exc.reason)
        return file_info(ann, path, labels)


_CHILD_DATASET: tuple[Dataset, LabelSet | None] | None = None


def init_worker_process(image_dir: str, save_dir: str, labels: LabelSet | None) -> None:
    """Worker-process initializer: build the dataset once, not once per batch."""
    global _CHILD_DATASET
    _CHILD_DATASET = (Dataset(image_dir, save_dir), labels)


def review_batch(names: list[str]) -> list[FileInfo]:
    """Full readings of ``names`` in a worker process set up by init_worker_process."""
    assert _CHILD_DATASET is not None
    dataset, labels = _CHILD_DATASET
    return [dataset.info(n, labels) for n in names]


def load_batch(names: list[str], vg: bool = False, dataset: Dataset | None = None
               ) -> list[tuple[ImageAnnotation | VGRecord | None, str | None]]:
    """(annotation or None, error or None) per name, in a worker set up by init_worker_process
    (or with ``dataset``, here). With ``vg`` a VGRecord instead of the annotation: VOC files
    are read by voc_vg_record (straight from the tree, the reader's verdicts, no model) and
    encoded in the worker, so only compact text crosses the process boundary."""
    if dataset is None:
        assert _CHILD_DATASET is not None
        dataset = _CHILD_DATASET[0]
    out: list[tuple[ImageAnnotation | VGRecord | None, str | None]] = []
    for name in names:
        try:
            if not vg:
                out.append((dataset.load(name, remember=False)[0], None))
                continue
            path = dataset.annotation_path(name)
            if path is None:
                out.append((None, None))
            elif path.lower().endswith(".xml"):
                out.append((voc_vg_record(read_file_bytes(path), path), None))
            else:
                ann = load_annotation(path, [dataset.image_dir])
                out.append((vg_record(ann, [r.key for r in ann.relations.values()]), None))
        except AnnotationFileError as exc:
            out.append((None, str(exc)))
    return out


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


def write_reference_entry(path: str, ann: ImageAnnotation) -> None:
    """Replace this image's entry in a reference JSON file and keep every other entry: the
    reference tool appends images to an existing file, so one file may hold several."""
    entries: list[object] = []
    if os.path.isfile(path):
        try:
            raw = json.loads(read_file_bytes(path))
        except (ValueError, RecursionError, AnnotationFileError):
            raw = None  # unreadable: only reached when the user chose to overwrite it
        if isinstance(raw, list):
            entries = raw
    new = to_createml_rel([ann])[0]
    for i, entry in enumerate(entries):
        if isinstance(entry, dict) and isinstance(entry.get("image"), str) and \
                os.path.basename(entry["image"]) == ann.filename:
            entries[i] = new
            break
    else:
        entries.append(new)
    _write_reference(path, entries)


def write_reference_copy(path: str, ann: ImageAnnotation) -> None:
    """A reference JSON holding this image alone: the user's version, kept apart from the
    dataset's file (the save dialog already asked before replacing ``path``)."""
    _write_reference(path, to_createml_rel([ann]))


def _write_reference(path: str, entries: Sequence[object]) -> None:
    atomic_write_text(path, json.dumps(entries, indent=2) + "\n")


def reference_losses(ann: ImageAnnotation) -> list[str]:
    """What the reference JSON cannot hold of ``ann`` (it names boxes by label, stores no flags,
    ids, robot position or foreign elements)."""
    out = []
    counts: dict[str, int] = {}
    for box in ann.boxes.values():
        counts[box.label] = counts.get(box.label, 0) + 1
    related = {ann.boxes[i].label for r in ann.relations.values()
               for i in (r.subject_id, r.object_id)}
    for label, n in counts.items():
        if n > 1 and label in related:
            out.append(f"{n} boxes are labelled {label!r}: the reference format names relation "
                       "ends by label, so the reference tool puts them all on the last one")
    if ann.verified:
        out.append("the verified flag is not stored")
    if ann.robot_position is not None:
        out.append("the robot position is not stored")
    if any(b.difficult or b.truncated for b in ann.boxes.values()):
        out.append("difficult/truncated flags are not stored")
    if ann.extra_xml or any(b.extra_xml for b in ann.boxes.values()):
        out.append("elements from other tools are not stored")
    return out


def load_annotation(path: str | os.PathLike[str], image_dirs: list[str] | None = None,
                    problems: list[tuple[str, str]] | None = None) -> ImageAnnotation:
    """Read any supported per-image file, chosen by its extension (``problems``: lenient VOC)."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    if ext == ".xml":
        return read_voc(path, problems)
    if ext == ".json":
        return read_createml_rel_single(path, image_dirs or [])
    raise AnnotationFileError(path, f"unknown annotation file type {ext!r}")
