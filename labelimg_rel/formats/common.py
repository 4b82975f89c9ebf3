"""Helpers every format reader shares: reading a file, checking numbers, ids and text.

Readers meet files from other tools and from hostile hands, so every number is range-checked
here (ids travel through 32-bit Qt ints, stamps through int64 arrays, sizes through pixel
buffers) and every problem becomes one AnnotationFileError line that names the file.
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
from typing import Any

from ..errors import AnnotationFileError
from ..limits import MAX_ANNOTATION_BYTES, size_text

MAX_ID = 2**31 - 1  # ids are C ints in Qt signals and widgets
INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1
MAX_SIDE = 100_000  # pixels: no camera frame is wider; larger sizes are corrupt or hostile
# XML 1.0 cannot hold these, and a label or predicate holding them could not be saved.
_BAD_TEXT = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\ud800-\udfff\ufffe\uffff]")


def short(raw: object, limit: int = 40) -> str:
    """repr() cut to a readable length, so a 5000-digit value still gives a one-line reason."""
    try:
        text = repr(raw)
    except ValueError:  # an int too long to print
        return "<a number with too many digits>"
    return text if len(text) <= limit else text[:limit] + "..."


def read_file_bytes(path: str | os.PathLike[str], max_bytes: int = MAX_ANNOTATION_BYTES) -> bytes:
    """The file's bytes. Opened non-blocking and checked on the open descriptor, so a FIFO or
    device is refused without waiting, in four system calls (exports read thousands). A file
    over ``max_bytes`` is refused at once: a sparse or corrupt file can claim gigabytes."""
    path = os.fspath(path)
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except OSError as exc:
        if os.path.isdir(path):  # Windows refuses to open a folder
            raise AnnotationFileError(path, "is a directory, expected a file") from None
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    try:
        st = os.fstat(fd)
        if stat.S_ISDIR(st.st_mode):
            raise AnnotationFileError(path, "is a directory, expected a file")
        if not stat.S_ISREG(st.st_mode):  # a FIFO or device would block or never end
            raise AnnotationFileError(path, "is not a regular file")
        if st.st_size > max_bytes:
            raise AnnotationFileError(path, f"is {size_text(st.st_size)}, larger than the "
                                            f"{size_text(max_bytes)} limit for this kind of file "
                                            "(a corrupt or foreign file?); not read")
        data = os.read(fd, st.st_size + 1)
        if len(data) == st.st_size:
            return data
        parts = [data]  # it grew or shrank since fstat: read on to the end
        total = len(data)
        while data:
            data = os.read(fd, 1 << 20)
            parts.append(data)
            total += len(data)
            if total > max_bytes:
                raise AnnotationFileError(path, f"grew past {size_text(max_bytes)} while being "
                                                "read; not read")
        return b"".join(parts)
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    finally:
        os.close(fd)


def load_json_bytes(data: bytes, path: str) -> Any:
    """JSON from bytes (a UTF-8 BOM is allowed); nesting and digit bombs become one line."""
    try:
        return json.loads(data.decode("utf-8-sig"))
    except UnicodeDecodeError as exc:
        raise AnnotationFileError(path, f"not UTF-8 text: {exc.reason} at byte {exc.start}"
                                  ) from None
    except json.JSONDecodeError as exc:
        raise AnnotationFileError(path, f"not valid JSON: {exc.msg} (line {exc.lineno})"
                                  ) from None
    except RecursionError:
        raise AnnotationFileError(path, "JSON is nested too deeply") from None
    except ValueError:  # int() digit limit: a number with thousands of digits
        raise AnnotationFileError(path, "JSON holds a number with too many digits") from None


def finite_number(raw: object, path: str, what: str) -> float:
    """A finite float from text or a JSON number; booleans and NaN/inf are refused."""
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        raise AnnotationFileError(path, f"{what} is not a number: {short(raw)}")
    try:
        value = float(raw)
    except OverflowError:  # an int beyond float range
        raise AnnotationFileError(path, f"{what} is out of range") from None
    except ValueError:
        raise AnnotationFileError(path, f"{what} is not a number: {short(raw)}") from None
    if not math.isfinite(value):
        raise AnnotationFileError(path, f"{what} is not finite: {short(raw)}")
    return value


def coordinate(raw: object, path: str, what: str, limit: int = 10 * MAX_SIDE) -> float:
    """A finite number within ``limit`` of the image: anything further is corrupt."""
    value = finite_number(raw, path, what)
    if abs(value) > limit:
        raise AnnotationFileError(path, f"{what} is out of range: {short(raw)}")
    return value


def image_side(raw: object, path: str, what: str) -> int:
    """A positive pixel size no larger than MAX_SIDE."""
    value = finite_number(raw, path, what)
    if value <= 0:
        raise AnnotationFileError(path, f"{what} {value:g} is not positive")
    if value > MAX_SIDE:
        raise AnnotationFileError(path, f"{what} {short(raw)} is out of range (at most "
                                        f"{MAX_SIDE} pixels)")
    return int(round(value))


def parse_id(raw: object, path: str, what: str) -> int:
    """An id in 1..MAX_ID from text or a JSON integer."""
    if isinstance(raw, bool) or not isinstance(raw, (int, str)):
        raise AnnotationFileError(path, f"{what}: id {short(raw)} is not an integer")
    try:
        value = int(raw)  # int() ignores surrounding whitespace
    except ValueError:
        raise AnnotationFileError(path, f"{what}: id {short(raw)} is not an integer") from None
    if not 0 < value <= MAX_ID:
        raise AnnotationFileError(path, f"{what}: id {short(value)} is out of range (ids are "
                                        f"1..{MAX_ID})")
    return value


def int64(raw: str) -> int | None:
    """An integer that fits int64, or None (too many digits, or out of range)."""
    try:
        value = int(raw)
    except ValueError:
        return None
    return value if INT64_MIN <= value <= INT64_MAX else None


def bad_text(text: str) -> str | None:
    """Why ``text`` cannot be a label or predicate (control characters, lone surrogates)."""
    m = _BAD_TEXT.search(text)
    if m is None:
        return None
    ch = m.group()
    kind = "a lone surrogate" if "\ud800" <= ch <= "\udfff" else "a control character"
    return f"holds {kind} (U+{ord(ch):04X})"


def check_text(text: str, path: str, what: str) -> str:
    """``text`` unchanged, or AnnotationFileError when it could not be written back."""
    why = bad_text(text)
    if why is not None:
        raise AnnotationFileError(path, f"{what} {why}")
    return text
