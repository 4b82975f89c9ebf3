"""The fast pose table reader: pandas' C parser (the ``[fast]`` extra) reads the needed columns.

Values are read by pandas as float64 (bit for bit what Python's float() gives: checked against
the streaming reader in the tests). Stamps are read as int64 where they are integers that no
float64 could have given (exact), else as text, turned into int64 nanoseconds with integer
arithmetic on the digits (never through a float), unusual spellings through the streaming
reader's own converter. A file that is not plain (a quote or comment mark, a row pandas splits
otherwise, a value it refuses, a non-finite value) gives None, and so does a file under
MIN_BYTES or any file without pandas: the streaming reader then reads it, skipping and counting
bad rows by line number.
"""

from __future__ import annotations

import codecs
import csv
import io
import mmap
import os
import warnings
from typing import Any

import numpy as np

from ..errors import AnnotationFileError
from ..pose_track import LoadReport, PoseTrack
from ._pose_layout import ISO, NS, Plan, converter, plan_columns, read_header, unit_from_magnitude
from ._pose_stream import too_many, track
from ._stamp_digits import text_stamps
from .common import INT64_MAX

# Importing pandas takes about as long as the streaming reader takes for 16 MB (~90 000 rostopic
# rows): smaller files, the many a command or the window opens, are read without it.
MIN_BYTES = 16 << 20
CHUNK_ROWS = 1 << 20  # rows pandas reads at a time: bounded memory for any file size
_HEAD = 1 << 16  # bytes read to find the header and the first row
_SCAN = 1 << 24  # bytes a block when looking for quotes and comment marks
_INT = frozenset(b"0123456789-")


def load_fast(fh: io.BufferedReader, path: str, prefer: str, max_rows: int) -> PoseTrack | None:
    """The track read by pandas, or None when the file is small, pandas is missing or the file
    is not plain."""
    try:
        if os.fstat(fh.fileno()).st_size < MIN_BYTES:
            return None
    except (AttributeError, OSError, ValueError):
        return None
    try:
        import pandas as pd
    except ImportError:
        return None
    head = fh.read(_HEAD)
    bom = 3 if head.startswith(codecs.BOM_UTF8) else 0
    cut = head.rfind(b"\n")
    if cut < 0 or not head[bom:cut].isascii() or b"\r" in head[:cut]:
        return None
    lines = [line + "\n" for line in head[bom:cut].decode("ascii").split("\n")]
    try:
        h = read_header(iter(lines))
        plan = plan_columns(h.names, prefer)
    except ValueError:
        return None  # the streaming reader gives the reason
    skip = h.lines if h.has_header else h.lines - 1
    first = next((ln for ln in lines[skip:] if ln.strip()), None)
    if first is None:
        return None
    cells = next(csv.reader([first], delimiter=h.delim, skipinitialspace=True)) if h.delim \
        else first.split()
    if len(cells) <= max(*plan.xyz_cols, *plan.stamp_cols):
        return None
    start = bom + sum(map(len, lines[:skip]))
    frame_id = None  # the first row's frame id is the track's (the streaming reader's rule)
    if plan.frame_col is not None and plan.frame_col < len(cells):
        frame_id = cells[plan.frame_col].strip() or None
    if _has_marks(fh, start):
        return None
    units: list[str | None] = list(plan.stamp_units)
    if units[0] is None:  # as the streaming reader: the unit from the first row's magnitude
        text = cells[plan.stamp_cols[0]].strip()
        units[0] = "iso" if ISO.match(text) else unit_from_magnitude(text)
    as_int = [units[k] != "iso" and bool(cells[c].strip()) and set(cells[c].strip().encode())
              <= _INT for k, c in enumerate(plan.stamp_cols)]
    try:
        try:
            got = _read_rows(pd, fh, start, h.delim, plan, units, as_int, frame_id, max_rows,
                             path)
        except _Ambiguous as exc:  # read those stamp columns again, as text
            as_int = [whole and c not in exc.cols
                      for c, whole in zip(plan.stamp_cols, as_int, strict=True)]
            got = _read_rows(pd, fh, start, h.delim, plan, units, as_int, frame_id, max_rows,
                             path)
    except (ValueError, OverflowError, UnicodeDecodeError, csv.Error,
            pd.errors.ParserError, pd.errors.EmptyDataError):
        return None  # a value or stamp pandas or the converter refuses: a bad row there
    if got is None:
        return None
    st, xyz, frame_id = got
    return track(st, xyz, frame_id, plan, units, path, LoadReport())


class _Ambiguous(Exception):
    """Integer stamp columns that pandas may have read through float64."""

    def __init__(self, cols: set[int]) -> None:
        super().__init__(sorted(cols))
        self.cols = cols


def _read_rows(pd: Any, fh: io.BufferedReader, start: int, delim: str | None, plan: Plan,
               units: list[str | None], as_int: list[bool], frame_id: str | None,
               max_rows: int, path: str) -> tuple[np.ndarray, np.ndarray, str | None] | None:
    """(stamps, xyz, frame id) of the rows from ``start``, read CHUNK_ROWS at a time (so text
    stamps never hold the whole file as Python strings); None where the streaming reader must
    read the file."""
    stamps: list[np.ndarray] = []
    coords: list[np.ndarray] = []
    rows = 0
    # pandas warns (RuntimeWarning on stderr) when a value overflows its cast; the rows are
    # checked below and a bad one goes to the streaming reader, which names it.
    with _reader(pd, fh, start, delim, plan, as_int, frame_id is None) as reader, \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for frame in reader:
            rows += len(frame)
            if rows > max_rows:  # the streaming reader's refusal, without reading on
                raise AnnotationFileError(path, too_many(max_rows))
            odd = {c for c, whole in zip(plan.stamp_cols, as_int, strict=True)
                   if whole and not _not_through_float(frame[c].to_numpy(dtype=np.int64))}
            if odd:
                raise _Ambiguous(odd)
            st = _stamps(frame, plan, units, as_int)
            xyz = np.empty((len(frame), 3))
            for k, c in enumerate(plan.xyz_cols):
                xyz[:, k] = frame[c].to_numpy(dtype=np.float64)
            if st is None or not np.isfinite(xyz).all():
                return None
            if plan.frame_col is not None and frame_id is None:
                frame_id = _first_text(frame[plan.frame_col])
            stamps.append(st)
            coords.append(xyz)
    if not rows:
        return None
    if len(stamps) == 1:
        return stamps[0], coords[0], frame_id
    return np.concatenate(stamps), np.concatenate(coords), frame_id


def _has_marks(fh: io.BufferedReader, start: int) -> bool:
    """Whether the rows hold a quote or a comment mark: the csv module joins the lines of a
    quoted field and the streaming reader drops comment rows, where pandas would read them as
    plain text of a column it does not read."""
    try:
        with mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as view:
            return view.find(b'"', start) >= 0 or view.find(b"#", start) >= 0
    except (OSError, ValueError):  # not a mappable file: read it
        fh.seek(start)
        while block := fh.read(_SCAN):
            if b'"' in block or b"#" in block:
                return True
        return False


def _not_through_float(values: np.ndarray) -> bool:
    """Whether an int64 column cannot have come through float64: pandas reads a column it
    cannot read as integers as floats and casts them back when all are whole numbers (a
    rounded 19-digit stamp, or a text the stamp parser reads otherwise). A column holding a
    value no double equals was read as integers; one whose values all are doubles must be
    read again as text."""
    with np.errstate(invalid="ignore"):
        return bool((values.astype(np.float64).astype(np.int64) != values).any())


def _reader(pd: Any, fh: io.BufferedReader, start: int, delim: str | None, plan: Plan,
            as_int: list[bool], frames: bool) -> Any:
    """pandas' chunked reader of the needed columns from ``start`` (the rows hold no quote or
    comment mark); stamp columns as int64 where ``as_int`` says so, else as text; the frame
    column with ``frames``."""
    fh.seek(start)
    dtypes: dict[int, object] = {c: np.float64 for c in plan.xyz_cols}
    if plan.frame_col is not None and frames:
        dtypes[plan.frame_col] = object
    for c, whole in zip(plan.stamp_cols, as_int, strict=True):
        dtypes[c] = np.int64 if whole else object
    options: dict[str, object] = {}
    if int(pd.__version__.split(".")[0]) < 3:  # pandas 3's default parser rounds correctly
        options["float_precision"] = "round_trip"
    # No quote or comment mark, so quoting and leading spaces need no option: the fields
    # are split as the csv module splits them (the number parsers skip leading spaces).
    return pd.read_csv(fh, sep=delim if delim else r"\s+", header=None, usecols=sorted(dtypes),
                       dtype=dtypes, engine="c", na_filter=False, chunksize=CHUNK_ROWS,
                       **options)


def _stamps(frame: Any, plan: Plan, units: list[str | None],
            as_int: list[bool]) -> np.ndarray | None:
    """int64 nanoseconds of every row as the streaming reader's converters give them; None
    where a sum leaves int64 (a bad row there); ValueError for a stamp that is no stamp."""
    total = None
    for c, unit, whole in zip(plan.stamp_cols, units, as_int, strict=True):
        unit = unit or "s"
        if whole:
            ns = _scaled(frame[c].to_numpy(dtype=np.int64), NS[unit])
        else:
            ns = text_stamps(frame[c].to_numpy(dtype=object), unit, converter(unit))
        if ns is None:
            return None
        if total is None:
            total = ns
        else:
            s = total + ns
            if (((total > 0) & (ns > 0) & (s < 0)) | ((total < 0) & (ns < 0) & (s >= 0))).any():
                return None
            total = s
    return total


def _scaled(values: np.ndarray, scale: int) -> np.ndarray | None:
    """values * scale in int64; None where that leaves int64 (a bad row for in_int64)."""
    if scale == 1:
        return values
    limit = INT64_MAX // scale
    if ((values > limit) | (values < -limit)).any():
        return None
    return values * scale


def _first_text(column: Any) -> str | None:
    """The first field that is not blank, stripped (the frame id), or None."""
    for value in column.tolist():
        if isinstance(value, str) and value.strip():
            return value.strip()
    return None
