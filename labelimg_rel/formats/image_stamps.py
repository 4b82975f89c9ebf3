"""Image capture times: from file names, or from a timestamp list beside the images.

Names: 19 digits are nanoseconds (``1650000000123456789.jpg``), ``secs.fraction``
(``1305031102.175304.png``), ``secs_nsecs``; 13 / 16 digits are ms / us. Lists: EuRoC
``data.csv`` (``#timestamp [ns],filename``), TUM ``rgb.txt`` (``seconds path``), or a two-column
``image,stamp`` CSV in either order.
"""

from __future__ import annotations

import csv
import os
import re
import stat

from ..errors import AnnotationFileError
from .common import short
from .poses import parse_stamp

_SECS_FRAC = re.compile(r"(?<!\d)(\d{9,10})\.(\d{1,9})(?!\d)")
_SECS_NSECS = re.compile(r"(?<!\d)(\d{9,10})_(\d{1,9})(?!\d)")
_DIGITS = re.compile(r"(?<!\d)(\d{10}|\d{13}|\d{16}|\d{19})(?!\d)")
_UNIT_BY_DIGITS = {10: "s", 13: "ms", 16: "us", 19: "ns"}


def stamp_from_name(name: str) -> int | None:
    """The capture time a file name spells, or None (no stamp, or one beyond int64 ns)."""
    stem = os.path.splitext(os.path.basename(name))[0]
    try:
        m = _SECS_FRAC.search(stem)
        if m:
            return parse_stamp(f"{m.group(1)}.{m.group(2)}", "s")
        m = _SECS_NSECS.search(stem)
        if m:
            return parse_stamp(f"{m.group(1)}.{m.group(2).rjust(9, '0')}", "s")
        m = _DIGITS.search(stem)
        if m:
            return parse_stamp(m.group(1), _UNIT_BY_DIGITS[len(m.group(1))])
    except ValueError:  # e.g. 9999999999.999999999 s is past the int64 nanosecond range
        return None
    return None


def _is_stamp(text: str) -> bool:
    return bool(re.fullmatch(r"\d+(\.\d+)?", text.strip()))


def load_image_stamps(path: str | os.PathLike[str]) -> dict[str, int]:
    """Image base name -> stamp (ns) from a timestamp list file."""
    path = os.fspath(path)
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO would block the open
            raise AnnotationFileError(path, "is not a regular file")
        with open(path, encoding="utf-8-sig", errors="replace", newline="") as fh:
            lines = [ln for ln in fh if ln.strip()]
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    out: dict[str, int] = {}
    unit = None
    for line_no, line in enumerate(lines, 1):
        text = line.strip()
        if text.startswith("#"):
            if "[ns]" in text:
                unit = "ns"
            continue
        try:
            cells = next(csv.reader([text])) if "," in text else text.split()
        except csv.Error as exc:  # e.g. a field over csv's 128 KiB limit
            raise AnnotationFileError(path, f"line {line_no}: {exc}") from None
        cells = [c.strip() for c in cells]
        if len(cells) < 2:
            continue
        stamp_col = 0 if _is_stamp(cells[0]) else (1 if _is_stamp(cells[1]) else None)
        if stamp_col is None:
            if line_no == 1:
                continue  # a header such as "image,stamp"
            raise AnnotationFileError(path, f"line {line_no}: no timestamp in {short(text)}")
        raw, name = cells[stamp_col], cells[1 - stamp_col]
        u = unit or ("s" if "." in raw else _UNIT_BY_DIGITS.get(len(raw), "ns"))
        try:
            out[os.path.basename(name)] = parse_stamp(raw, u)
        except ValueError:
            raise AnnotationFileError(path, f"line {line_no}: stamp {short(raw)} is out of "
                                            "range (int64 nanoseconds)") from None
    if not out:
        raise AnnotationFileError(path, "no image timestamps found")
    return out
