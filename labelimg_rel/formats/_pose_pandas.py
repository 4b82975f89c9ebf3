"""pandas' C parser as a pose table backend (_pose_fast tries it after pyarrow).

Values are read by pandas as float64 (bit for bit what Python's float() gives: checked against
the streaming reader in the tests). Stamps are read as int64 where they are integers that no
float64 could have given (exact), else as text, turned into int64 nanoseconds with integer
arithmetic on the digits (never through a float), unusual spellings through the streaming
reader's own converter. Anything pandas or the converter refuses gives None.
"""

from __future__ import annotations

import csv
import io
import warnings
from typing import Any

import numpy as np

from ..errors import AnnotationFileError
from ._pose_fast import Layout, Rows, first_text, has_bytes, is_ascii, scaled, sum_stamps
from ._pose_layout import Plan, converter
from ._pose_stream import too_many
from ._stamp_digits import text_stamps

CHUNK_ROWS = 1 << 20  # rows pandas reads at a time: bounded memory for any file size
# What str.split() takes for whitespace beside spaces and tabs: the other ASCII controls it
# splits at; and a Unicode space (U+00A0, U+2003, ...) is non-ASCII.
ODD_WHITESPACE = (b"\x0b", b"\x0c", b"\x1c", b"\x1d", b"\x1e", b"\x1f")


def available() -> bool:
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


def read(fh: io.BufferedReader, lay: Layout, max_rows: int, path: str) -> Rows | None:
    """(stamps, xyz, frame id) of the rows, or None where pandas cannot be trusted with them."""
    import pandas as pd

    # The csv module joins the lines of a quoted field and the streaming reader drops comment
    # rows, where pandas would read them as plain text of a column it does not read.
    if has_bytes(fh, lay.start, (b'"', b"#")):
        return None
    if lay.delim is None and (has_bytes(fh, lay.start, ODD_WHITESPACE)
                              or not is_ascii(fh, lay.start)):
        return None  # pandas splits at spaces and tabs only, str.split() at these too
    as_int = lay.as_int
    try:
        try:
            return _read_rows(pd, fh, lay, as_int, max_rows, path)
        except _Ambiguous as exc:  # read those stamp columns again, as text
            as_int = [whole and c not in exc.cols
                      for c, whole in zip(lay.plan.stamp_cols, as_int, strict=True)]
            return _read_rows(pd, fh, lay, as_int, max_rows, path)
    except (ValueError, OverflowError, UnicodeDecodeError, csv.Error,
            pd.errors.ParserError, pd.errors.EmptyDataError):
        return None  # a value or stamp pandas or the converter refuses: a bad row there


class _Ambiguous(Exception):
    """Integer stamp columns that pandas may have read through float64."""

    def __init__(self, cols: set[int]) -> None:
        super().__init__(sorted(cols))
        self.cols = cols


def _read_rows(pd: Any, fh: io.BufferedReader, lay: Layout, as_int: list[bool],
               max_rows: int, path: str) -> Rows | None:
    """(stamps, xyz, frame id) of the rows, read CHUNK_ROWS at a time (so text stamps never
    hold the whole file as Python strings); None where the streaming reader must read the
    file."""
    plan, frame_id = lay.plan, lay.frame_id
    stamps: list[np.ndarray] = []
    coords: list[np.ndarray] = []
    rows = 0
    # pandas warns (RuntimeWarning on stderr) when a value overflows its cast; the rows are
    # checked below and a bad one goes to the streaming reader, which names it.
    with _reader(pd, fh, lay, as_int, frame_id is None) as reader, warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        for frame in reader:
            rows += len(frame)
            if rows > max_rows:  # the streaming reader's refusal, without reading on
                raise AnnotationFileError(path, too_many(max_rows))
            odd = {c for c, whole in zip(plan.stamp_cols, as_int, strict=True)
                   if whole and not _not_through_float(frame[c].to_numpy(dtype=np.int64))}
            if odd:
                raise _Ambiguous(odd)
            st = _stamps(frame, plan, lay.units, as_int)
            xyz = np.empty((len(frame), 3))
            for k, c in enumerate(plan.xyz_cols):
                xyz[:, k] = frame[c].to_numpy(dtype=np.float64)
            if st is None or not np.isfinite(xyz).all():
                return None
            if plan.frame_col is not None and frame_id is None:
                frame_id = first_text(frame[plan.frame_col].tolist())
            stamps.append(st)
            coords.append(xyz)
    if not rows:
        return None
    if len(stamps) == 1:
        return stamps[0], coords[0], frame_id
    return np.concatenate(stamps), np.concatenate(coords), frame_id


def _not_through_float(values: np.ndarray) -> bool:
    """Whether an int64 column cannot have come through float64: pandas reads a column it
    cannot read as integers as floats and casts them back when all are whole numbers (a
    rounded 19-digit stamp, or a text the stamp parser reads otherwise). A column holding a
    value no double equals was read as integers; one whose values all are doubles must be
    read again as text."""
    with np.errstate(invalid="ignore"):
        return bool((values.astype(np.float64).astype(np.int64) != values).any())


def _reader(pd: Any, fh: io.BufferedReader, lay: Layout, as_int: list[bool],
            frames: bool) -> Any:
    """pandas' chunked reader of the needed columns (the rows hold no quote or comment mark);
    stamp columns as int64 where ``as_int`` says so, else as text; the frame column with
    ``frames``."""
    plan = lay.plan
    fh.seek(lay.start)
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
    return pd.read_csv(fh, sep=lay.delim if lay.delim else r"\s+", header=None,
                       usecols=sorted(dtypes), dtype=dtypes, engine="c", na_filter=False,
                       chunksize=CHUNK_ROWS, **options)


def _stamps(frame: Any, plan: Plan, units: list[str | None],
            as_int: list[bool]) -> np.ndarray | None:
    """int64 nanoseconds of every row as the streaming reader's converters give them; None
    where a sum leaves int64 (a bad row there); ValueError for a stamp that is no stamp."""
    columns = []
    for c, unit, whole in zip(plan.stamp_cols, units, as_int, strict=True):
        if whole:
            columns.append(scaled(frame[c].to_numpy(dtype=np.int64), unit))
        else:
            columns.append(text_stamps(frame[c].to_numpy(dtype=object), unit or "s",
                                       converter(unit or "s")))
    return sum_stamps(columns)
