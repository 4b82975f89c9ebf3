"""YOLO text files as LabelImg writes them: one ``<stem>.txt`` per image, a line
``class cx cy w h`` per box (centre and size as fractions of the image), and ``classes.txt``
beside them whose line order is the class index.

YOLO holds boxes and class names only: no relations, no difficult flag, no image size (it comes
from the image). Reading follows LabelImg's ``YoloReader`` (fractions clamped to 0..1, then
rounded to pixels); writing gives the bytes LabelImg's ``YOLOWriter`` gives (six decimals).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from ..errors import AnnotationFileError
from ..images import IMAGE_EXTENSIONS
from ..model import ImageAnnotation
from .common import check_text, finite_number, read_file_bytes

CLASSES_FILE = "classes.txt"
MAX_CLASSES = 100_000  # a class index beyond this is a corrupt file, not a label set


def _text(data: bytes, path: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise AnnotationFileError(path, f"not UTF-8 text: {exc.reason} at byte {exc.start}"
                                  ) from None


def parse_classes(data: bytes, path: str) -> list[str]:
    """The class names, one a line (blank lines at the end ignored, as LabelImg does)."""
    names = [line.strip() for line in _text(data, path).splitlines()]
    while names and not names[-1]:
        names.pop()
    if not names:
        raise AnnotationFileError(path, "holds no class names (one name a line is expected)")
    for i, name in enumerate(names, 1):
        if not name:
            raise AnnotationFileError(path, f"line {i} is empty: a class index would have no "
                                            "name")
        check_text(name, path, f"class on line {i}")
    if len(set(names)) != len(names):
        dup = next(n for n in names if names.count(n) > 1)
        raise AnnotationFileError(path, f"names class {dup!r} twice: its index is ambiguous")
    return names


def read_classes(path: str | os.PathLike[str]) -> list[str]:
    path = os.fspath(path)
    return parse_classes(read_file_bytes(path), path)


def parse_yolo(data: bytes, path: str, classes: Sequence[str], width: int, height: int,
               filename: str) -> ImageAnnotation:
    """The boxes of one YOLO file for an image of ``width`` x ``height`` pixels. A class index
    without a name in ``classes`` is an error (its label would be unknown), not a dropped box."""
    ann = ImageAnnotation(filename=filename, width=width, height=height)
    for n, line in enumerate(_text(data, path).splitlines(), 1):
        fields = line.split()
        if not fields:
            continue
        if len(fields) != 5:
            raise AnnotationFileError(path, f"line {n}: expected 'class cx cy w h' (5 fields), "
                                            f"found {len(fields)} (segments and scores are "
                                            "not boxes)")
        raw = fields[0]
        if not (raw.isascii() and raw.isdigit() and len(raw) < 7) \
                or int(raw) >= min(len(classes), MAX_CLASSES):
            raise AnnotationFileError(path, f"line {n}: class {raw[:20]!r} is not an index of "
                                            f"the {len(classes)} class names; add its name to "
                                            f"{CLASSES_FILE} or pass --classes")
        cx, cy, w, h = (finite_number(v, path, f"line {n}: {what}")
                        for v, what in zip(fields[1:], ("cx", "cy", "w", "h"), strict=True))
        if w < 0 or h < 0:
            raise AnnotationFileError(path, f"line {n}: negative box size")
        x0, x1 = max(cx - w / 2, 0.0), min(cx + w / 2, 1.0)
        y0, y1 = max(cy - h / 2, 0.0), min(cy + h / 2, 1.0)
        rect = (round(x0 * width), round(y0 * height), round(x1 * width), round(y1 * height))
        if rect[2] <= rect[0] or rect[3] <= rect[1]:
            raise AnnotationFileError(path, f"line {n}: the box lies outside the image or has "
                                            "no area")
        ann.add_box(classes[int(raw)], rect)
    return ann


def yolo_text(ann: ImageAnnotation, classes: list[str]) -> str:
    """The image's YOLO lines; a label not in ``classes`` is appended to it (as LabelImg
    does), so the caller writes the grown list to ``classes.txt``."""
    lines = []
    for box in ann.boxes.values():
        if box.label not in classes:
            classes.append(box.label)
        cx = (box.xmin + box.xmax) / 2 / ann.width
        cy = (box.ymin + box.ymax) / 2 / ann.height
        lines.append(f"{classes.index(box.label)} {cx:.6f} {cy:.6f} "
                     f"{box.width / ann.width:.6f} {box.height / ann.height:.6f}\n")
    return "".join(lines)


def yolo_losses(ann: ImageAnnotation) -> list[str]:
    """What a YOLO file cannot hold of ``ann``: said before anything is written."""
    out = []
    if ann.relations:
        out.append(f"{len(ann.relations)} relation(s) (YOLO holds boxes only)")
    difficult = sum(1 for b in ann.boxes.values() if b.difficult)
    if difficult:
        out.append(f"the difficult flag of {difficult} box(es)")
    return out


def image_of(txt_path: str, image_dirs: Sequence[str]) -> str:
    """The image a YOLO file labels: same stem, in ``image_dirs`` or beside the file."""
    stem = os.path.splitext(os.path.basename(txt_path))[0]
    dirs = list(dict.fromkeys([*image_dirs, os.path.dirname(os.path.abspath(txt_path))]))
    for folder in dirs:
        for ext in sorted(IMAGE_EXTENSIONS):
            for cand in (stem + ext, stem + ext.upper()):
                if os.path.isfile(os.path.join(folder, cand)):
                    return os.path.join(folder, cand)
    raise AnnotationFileError(txt_path, f"no image named {stem}.* in {', '.join(dirs)}; YOLO "
                                        "stores no image size (give the image folder with "
                                        "--images)")
