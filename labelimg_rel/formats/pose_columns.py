"""Column reading of regular pose tables with numpy: the fast path of ``poses.load_poses``.

A block of rows is split by finding every delimiter at once; each needed column becomes a
fixed-width byte array that numpy converts with Python's own int() and float() rules, so a
value means exactly what the streaming reader would make of it (stamps stay exact int64
nanoseconds: the integer digits are never a float). Anything the streaming reader would treat
row by row (quotes, comments, blank or short rows, a bad value, control or non-ASCII bytes)
makes the block irregular: the caller then reads the whole file with the streaming reader,
which skips and counts bad rows with their line numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import BinaryIO

import numpy as np

from .common import INT64_MAX, INT64_MIN

MAX_FIELD = 64  # bytes: a longer number is no pose value, and csv might refuse the row
_NS_DIGITS = {"ns": 0, "us": 3, "ms": 6, "s": 9}


BLOCK = 4 << 20  # bytes of rows per numpy pass: memory stays bounded for any file size


class Irregular(Exception):
    """The file needs the streaming reader."""


class TooMany(Exception):
    """More rows than the caller's limit."""


def read_columns(fh: BinaryIO, sep: int, stamp_cols: tuple[int, ...],
                 xyz_cols: tuple[int, int, int], frame_col: int | None,
                 units: list[str | None], converters: Callable[[str], list[Callable[[str], int]]],
                 max_rows: int) -> tuple[np.ndarray, np.ndarray, str | None] | None:
    """(stamps in file order, xyz, frame id) of the rows from ``fh``'s position on, block by
    block; None for no rows. ``converters(first stamp text)`` fixes the stamp units (it may
    fill ``units``) and gives the streaming reader's converters."""
    need = max(*xyz_cols, *stamp_cols) + 1
    convert, frame_id, ncols, rows = None, None, None, 0
    parts: list[tuple[np.ndarray, np.ndarray]] = []
    carry = b""
    while True:
        chunk = fh.read(BLOCK)
        block, carry = carry + chunk, b""
        if chunk:
            end = block.rfind(b"\n") + 1
            block, carry = block[:end], block[end:]
            if not block:
                continue
        elif not block:
            break
        elif not block.endswith(b"\n"):
            block += b"\n"
        starts, ends, ncols = split_block(block, sep, ncols)
        if ncols < need:
            raise Irregular()
        col = stamp_cols[0]
        if convert is None:
            convert = converters(block[starts[0, col]:ends[0, col]].decode("ascii").strip())
        arr = _padded(block)
        st = stamp_column(arr, starts[:, col], ends[:, col], units[0] or "s", convert[0])
        if len(stamp_cols) == 2:
            col = stamp_cols[1]
            st = add_exact(st, stamp_column(arr, starts[:, col], ends[:, col],
                                            units[1] or "s", convert[1]))
        xyz = np.stack([float_column(arr, starts[:, c], ends[:, c]) for c in xyz_cols], axis=1)
        if frame_id is None and frame_col is not None and frame_col < ncols:
            frame_id = first_text(block, starts[:, frame_col], ends[:, frame_col])
        rows += len(st)
        if rows > max_rows:
            raise TooMany()
        parts.append((st, xyz))
    if not parts:
        return None
    return (np.concatenate([p[0] for p in parts]), np.concatenate([p[1] for p in parts]),
            frame_id)


def split_block(block: bytes, sep: int, ncols: int | None) -> tuple[np.ndarray, np.ndarray, int]:
    """(field starts, field ends, columns): (rows, ncols) offsets into ``block``, which holds
    whole lines each ending in b"\\n"; every line must have the same number of fields."""
    if b'"' in block or b"#" in block or b"\r" in block:
        raise Irregular()
    arr = np.frombuffer(block, dtype=np.uint8)
    if arr.size == 0 or int(arr.max()) > 126:
        raise Irregular()
    is_nl = arr == 10
    is_sep = arr == sep
    rows = int(np.count_nonzero(is_nl))
    control = int(np.count_nonzero(arr < 32))
    if control != rows + (int(np.count_nonzero(is_sep)) if sep < 32 else 0):
        raise Irregular()  # NUL, CR, form feed...: the csv module treats these its own way
    ends = np.flatnonzero(is_sep | is_nl)
    if ncols is None:
        ncols = int(np.argmax(is_nl[ends])) + 1
    if ends.size != rows * ncols:
        raise Irregular()
    ends = ends.reshape(rows, ncols)  # type: ignore[assignment]  # 1-D until here
    if not (is_nl[ends[:, -1]].all() and (ncols == 1 or is_sep[ends[:, :-1]].all())):
        raise Irregular()
    starts = np.empty_like(ends)
    starts[:, 1:] = ends[:, :-1] + 1
    starts[0, 0] = 0
    starts[1:, 0] = ends[:-1, -1] + 1
    if (ends - starts == 0).any() or (ends - starts > MAX_FIELD).any():
        raise Irregular()  # an empty field (two delimiters, a blank line) or a huge one
    return starts, ends, ncols


def _fixed(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """The fields as a numpy bytes array (zero-padded, which numpy strips); ``arr`` is the
    block with MAX_FIELD zero bytes after it (``_padded``), so every window fits."""
    width = int((ends - starts).max())
    mat = np.lib.stride_tricks.sliding_window_view(arr, width)[starts]
    mat[np.arange(width) >= (ends - starts)[:, None]] = 0
    return mat.view(f"S{width}").ravel()


def _padded(block: bytes) -> np.ndarray:
    return np.frombuffer(block + bytes(MAX_FIELD), dtype=np.uint8)


def first_text(block: bytes, starts: np.ndarray, ends: np.ndarray) -> str | None:
    """The first field that is not blank, stripped (the frame id), or None."""
    text = block[starts[0]:ends[0]].decode("ascii").strip()
    if text:
        return text
    arr = np.frombuffer(block, dtype=np.uint8)
    filled = np.concatenate(([0], np.cumsum(arr != 32)))
    hit = np.flatnonzero(filled[ends] - filled[starts] > 0)
    return block[starts[hit[0]]:ends[hit[0]]].decode("ascii").strip() if hit.size else None


def add_exact(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a + b in int64; Irregular where the sum leaves int64 (a bad row for in_int64)."""
    total = a + b
    if (((a > 0) & (b > 0) & (total < 0)) | ((a < 0) & (b < 0) & (total >= 0))).any():
        raise Irregular()
    return total


def float_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """float() of every field; Irregular when one is not a finite number."""
    try:
        values = _fixed(arr, starts, ends).astype(np.float64)
    except ValueError:
        raise Irregular() from None
    if not np.isfinite(values).all():
        raise Irregular()
    return values


def stamp_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray, unit: str,
                 convert: Callable[[str], int]) -> np.ndarray:
    """Exact int64 nanoseconds of every field in ``unit``, equal to what ``convert`` (the
    streaming reader's converter) gives. Integer ns text goes through numpy with int()'s rules;
    plain ``[-]whole[.frac]`` text is split into integer parts (never a float); any other
    field goes through ``convert`` itself. Irregular when a field is no stamp."""
    fixed = _fixed(arr, starts, ends)
    if unit == "ns":
        try:
            return fixed.astype(np.int64)  # int() rules; OverflowError beyond int64
        except (ValueError, OverflowError):
            pass
    ok, values = _decimal_ns(fixed, _NS_DIGITS.get(unit, 0))
    if unit not in _NS_DIGITS:
        ok[:] = False
    try:
        for i in np.flatnonzero(~ok).tolist():
            values[i] = convert(fixed[i].decode("ascii"))
    except (ValueError, OverflowError):
        raise Irregular() from None
    return values


_POW10 = 10 ** np.arange(19, dtype=np.int64)


def _decimal_ns(fixed: np.ndarray, digits: int) -> tuple[np.ndarray, np.ndarray]:
    """(ok, ns) for fields of the form ``[-]whole[.frac]``: parse_stamp's arithmetic (whole
    times 10**digits plus the first ``digits`` fraction digits) in int64; ``ok`` is False where
    a field has another form or would not fit, and its value is left for the caller."""
    n = len(fixed)
    mat = fixed.view(np.uint8).reshape(n, -1)
    pos = np.arange(mat.shape[1])
    length = np.count_nonzero(mat, axis=1)
    neg = (mat[:, 0] == 45).astype(np.int64)
    is_dot = mat == 46
    dots = np.count_nonzero(is_dot, axis=1)
    dotpos = np.where(dots > 0, np.argmax(is_dot, axis=1), length)
    digit = (mat >= 48) & (mat <= 57)
    inside = (pos >= neg[:, None]) & (pos < length[:, None])
    ok = (dots <= 1) & ((digit | is_dot) == inside).all(axis=1) \
        & (np.count_nonzero(digit, axis=1) > 0) & (dotpos - neg <= 18)
    d = mat.astype(np.int64) - 48
    whole_exp = dotpos[:, None] - 1 - pos
    in_whole = digit & (pos < dotpos[:, None]) & (whole_exp >= 0) & ok[:, None]
    whole = (np.where(in_whole, d, 0) * _POW10[np.clip(whole_exp, 0, 18)]).sum(axis=1)
    scale = 10 ** digits
    ok &= whole <= (INT64_MAX - (scale - 1)) // scale
    frac_exp = digits - (pos - dotpos[:, None])
    in_frac = digit & (pos > dotpos[:, None]) & (frac_exp >= 0) & ok[:, None]
    frac = (np.where(in_frac, d, 0) * _POW10[np.clip(frac_exp, 0, 18)]).sum(axis=1)
    values = np.where(ok, whole, 0) * scale + frac
    values[neg == 1] *= -1
    assert values.min(initial=0) >= INT64_MIN
    return ok, values
