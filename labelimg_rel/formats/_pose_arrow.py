"""pyarrow's CSV reader as a pose table backend (_pose_fast tries it first: the fastest).

Values are read as float64 (pyarrow's parser rounds correctly: bit for bit what Python's float()
gives, checked against the streaming reader in the tests). Integer stamp columns are read as
int64 (exact, no float in between); other stamps as text, whose bytes go straight from pyarrow's
buffers to the digit arithmetic of _stamp_digits (no Python string a row). Anything pyarrow or
the converter refuses gives None (the next reader then reads the file).

pyarrow splits a line at one character where the streaming reader's csv module honours quotes
(so a comma table is read here only without quotes, comment marks or NUL bytes) and its
str.split() merges runs of whitespace. So a whitespace table is read here only when the cells
up to the last one used are what str.split() gives: none empty (two spaces, a leading space),
none holding other whitespace, no comment mark; pyarrow itself refuses a row of another width.
Checked on the cells pyarrow hands back, never by scanning the file again.
"""

from __future__ import annotations

import io
import os
from typing import Any

import numpy as np

from ..errors import AnnotationFileError
from ._pose_fast import Layout, Rows, first_text, has_bytes, scaled, sum_stamps
from ._pose_layout import converter
from ._pose_stream import too_many
from ._stamp_digits import matrix_stamps

BLOCK_BYTES = 16 << 20  # bytes pyarrow parses at a time: bounded memory for any file size
# Bytes no cell of a whitespace table holds for str.split(): whitespace, NUL, non-ASCII (a
# Unicode space is two or three of them).
_NOT_IN_A_CELL = np.zeros(256, dtype=bool)
_NOT_IN_A_CELL[[0, 9, 10, 11, 12, 13, 28, 29, 30, 31, 32]] = True
_NOT_IN_A_CELL[128:] = True


class _Declined(Exception):
    """The cells are not what the streaming reader would split."""


def available() -> bool:
    try:
        import pyarrow.csv  # noqa: F401
    except ImportError:
        return False
    return True


def read(fh: io.BufferedReader, lay: Layout, max_rows: int, path: str) -> Rows | None:
    """(stamps, xyz, frame id) of the rows, or None where pyarrow cannot be trusted with them."""
    import pyarrow as pa

    if lay.delim is not None and has_bytes(fh, lay.start, (b'"', b"#", b"\x00")):
        return None
    as_int = lay.as_int
    while True:
        try:
            source = _own_reader(fh, lay.start, path)
        except OSError:
            return None
        try:
            return _read_rows(source, lay, as_int, max_rows, path)
        except _Declined:
            return None
        except (pa.ArrowException, ValueError, OverflowError,
                UnicodeDecodeError):
            if not any(as_int):
                return None  # a value or stamp pyarrow or the converter refuses: a bad row
            as_int = [False] * len(as_int)  # a stamp int64 refused ('...5.0'?): as text
        finally:
            source.close()


def _own_reader(fh: io.BufferedReader, start: int, path: str) -> Any:
    """pyarrow's own reader of the file from ``start`` (it reads ahead in threads, so never
    through ``fh``). Read, not memory-mapped: a file another program truncates while it is
    read would end the process with SIGBUS, which Python cannot catch. On Linux the same open
    file is opened again through /proc (a file renamed over ``path`` meanwhile is not read)."""
    import pyarrow as pa

    again = f"/proc/self/fd/{fh.fileno()}"
    source = pa.OSFile(again if os.path.exists(again) else path, "r")
    source.seek(start)
    return source


def _column_types(lay: Layout, as_int: list[bool]) -> dict[str, Any]:
    """The columns read and their types: xyz float64, stamps int64 or text, the frame id text
    while unknown; for a whitespace table also every other cell up to the last one used, as
    text, to check."""
    import pyarrow as pa

    plan = lay.plan
    types: dict[str, Any] = {f"f{c}": pa.float64() for c in plan.xyz_cols}
    for c, whole in zip(plan.stamp_cols, as_int, strict=True):
        types[f"f{c}"] = pa.int64() if whole else pa.string()
    if plan.frame_col is not None and (lay.frame_id is None or lay.delim is None):
        types[f"f{plan.frame_col}"] = pa.string()
    if lay.delim is None:
        for c in range(max(_cols(types)) + 1):
            types.setdefault(f"f{c}", pa.string())
    return types


def _cols(types: dict[str, Any]) -> list[int]:
    return [int(name[1:]) for name in types]


def _read_rows(rows: Any, lay: Layout, as_int: list[bool], max_rows: int,
               path: str) -> Rows | None:
    from pyarrow import csv as pa_csv

    plan, frame_id = lay.plan, lay.frame_id
    types = _column_types(lay, as_int)
    used = {f"f{c}" for c in (*plan.xyz_cols, *plan.stamp_cols)}
    checked = [n for n in types if lay.delim is None and n not in used]
    reader = pa_csv.open_csv(
        rows,
        read_options=pa_csv.ReadOptions(autogenerate_column_names=True,
                                        block_size=BLOCK_BYTES),
        parse_options=pa_csv.ParseOptions(delimiter=lay.delim or " ", quote_char=False,
                                          double_quote=False, escape_char=False,
                                          newlines_in_values=False, ignore_empty_lines=True),
        convert_options=pa_csv.ConvertOptions(column_types=types, include_columns=list(types),
                                              null_values=[], strings_can_be_null=False,
                                              quoted_strings_can_be_null=False,
                                              check_utf8=True))
    stamps: list[np.ndarray] = []
    coords: list[np.ndarray] = []
    rows = 0
    for batch in reader:
        n = batch.num_rows
        if not n:
            continue
        rows += n
        if rows > max_rows:  # the streaming reader's refusal, without reading on
            raise AnnotationFileError(path, too_many(max_rows))
        for name in checked:
            _check_cells(batch.column(name), first=name == "f0")
        columns = []
        for c, unit, whole in zip(plan.stamp_cols, lay.units, as_int, strict=True):
            col = batch.column(f"f{c}")
            if whole:
                columns.append(scaled(col.to_numpy(), unit))
            else:
                columns.append(_text_column_stamps(col, unit or "s", lay.delim is None))
        st = sum_stamps(columns)
        xyz = np.empty((n, 3))
        for k, c in enumerate(plan.xyz_cols):
            xyz[:, k] = batch.column(f"f{c}").to_numpy()
        if st is None or not np.isfinite(xyz).all():
            return None
        if plan.frame_col is not None and frame_id is None:
            frame_id = first_text(batch.column(f"f{plan.frame_col}").to_pylist())
        stamps.append(st)
        coords.append(xyz)
    if not rows:
        return None
    if len(stamps) == 1:
        return stamps[0], coords[0], frame_id
    return np.concatenate(stamps), np.concatenate(coords), frame_id


def _buffers(col: Any) -> tuple[np.ndarray, np.ndarray]:
    """(offsets, bytes) of a pyarrow string column: text i is bytes[offsets[i]:offsets[i+1]]."""
    _validity, offsets_buf, data_buf = col.buffers()
    offsets = np.frombuffer(offsets_buf, dtype=np.int32, count=len(col) + 1,
                            offset=4 * col.offset)
    data = np.frombuffer(data_buf, dtype=np.uint8) if data_buf is not None else \
        np.zeros(0, dtype=np.uint8)
    return offsets, data


def _check_cells(col: Any, first: bool) -> None:
    """_Declined unless every cell of a whitespace table's text column is one str.split()
    token: not empty, no whitespace or non-ASCII byte; in the first column no comment mark."""
    offsets, data = _buffers(col)
    if len(col) and int(np.diff(offsets).min()) == 0:
        raise _Declined
    if _NOT_IN_A_CELL[data[offsets[0]:offsets[-1]]].any():
        raise _Declined
    if first and len(col) and (data[offsets[:-1]] == ord("#")).any():
        raise _Declined


def _text_column_stamps(col: Any, unit: str, whitespace_table: bool) -> np.ndarray:
    """int64 nanoseconds of a pyarrow string column, read from its offset and data buffers
    (rows padded with NUL to the longest), each as the streaming reader's converter gives it."""
    n = len(col)
    offsets, data = _buffers(col)
    lengths = np.diff(offsets)
    width = int(lengths.max()) if n else 0
    if not data[offsets[0]:offsets[-1]].all():
        raise _Declined  # a NUL would end the text early for the digit arithmetic
    m = None
    if width and int(lengths.min()) == width:  # one width (fixed-format writers): a view
        m = data[offsets[0]:offsets[-1]].reshape(n, width)
    elif width:
        place = np.arange(width)
        inside = place < lengths[:, None]
        m = np.zeros((n, width), dtype=np.uint8)
        m[inside] = data[(offsets[:-1, None] + place)[inside]]

    def text_at(i: int) -> str:
        text = data[offsets[i]:offsets[i + 1]].tobytes().decode("utf-8")
        if whitespace_table and (not text or any(ch.isspace() or ch == "#" for ch in text)):
            raise _Declined  # str.split() would have split this cell otherwise
        return text

    return matrix_stamps(m, n, unit, converter(unit), text_at)
