"""Column reading of regular pose tables with numpy: the fast path of ``poses.load_poses``.

Fast because no Python object is made per field: a block of whole lines is split by one pass
that finds every delimiter, and each needed column is read at once: its digits by pose_digits
(whole-word integer arithmetic), its values by pose_numbers (exact as Python's float() and the
stamp converter read them). Anything the streaming reader would treat row by row (quotes,
comments, blank or short rows, a bad value, control or non-ASCII bytes) makes the block
irregular: the caller then reads the whole file with the streaming reader, which skips and
counts bad rows with their line numbers. Memory: one block of text and the result arrays,
sized from the file.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Iterator

import numpy as np

from .pose_numbers import Irregular, float_column, stamp_column

__all__ = ["BLOCK", "PAD", "Irregular", "TooMany", "float_column", "read_columns",
           "stamp_column"]

BLOCK = 1 << 20  # bytes of rows per numpy pass: memory stays bounded for any file size
PAD = 32  # bytes before each block, so that a field's word window never starts before it
_FILLER = b"A" * PAD  # no delimiter, digit, control, 'e' or special character: never a field


class TooMany(Exception):
    """More rows than the caller's limit."""


def read_columns(fh: io.BufferedIOBase, sep: int, stamp_cols: tuple[int, ...],
                 xyz_cols: tuple[int, int, int], frame_col: int | None,
                 units: list[str | None], converters: Callable[[str], list[Callable[[str], int]]],
                 max_rows: int) -> tuple[np.ndarray, np.ndarray, str | None] | None:
    """(stamps in file order, xyz, frame id) of the rows from ``fh``'s position on, block by
    block; None for no rows. ``converters(first stamp text)`` fixes the stamp units (it may
    fill ``units``) and gives the streaming reader's converters."""
    need = max(*xyz_cols, *stamp_cols) + 1
    convert, frame_id, ncols = None, None, None
    out = _Rows(fh, max_rows)
    for buf, end in _blocks(fh, BLOCK):
        arr = np.frombuffer(buf, dtype=np.uint8, count=end)
        ends, ncols = split_block(buf, arr, sep, ncols)
        if ncols < need:
            raise Irregular()
        cache: dict[int, np.ndarray] = {}
        if sep == 32:  # str.split() merges runs of spaces, so no column up to the last one
            # read may be empty (the columns read are checked as they are parsed)
            for c in set(range(need)) - {*stamp_cols, *xyz_cols}:
                s, e = field_bounds(ends, c, cache)
                if (s == e).any():
                    raise Irregular()
        bounds = [field_bounds(ends, c, cache) for c in stamp_cols]
        if convert is None:
            s, e = bounds[0]
            convert = converters(_text(arr, int(s[0]), int(e[0])).strip())
        spaces = sep != 32
        st = stamp_column(arr, *bounds[0], units[0] or "s", convert[0], spaces)
        if len(stamp_cols) == 2:
            st = add_exact(st, stamp_column(arr, *bounds[1], units[1] or "s", convert[1],
                                            spaces))
        stamps, xyz = out.take(len(st), end - PAD)
        stamps[:] = st
        for k, c in enumerate(xyz_cols):
            xyz[:, k] = float_column(arr, *field_bounds(ends, c, cache), spaces)
        if frame_id is None and frame_col is not None and frame_col < ncols:
            frame_id = first_text(arr, *field_bounds(ends, frame_col, cache))
    return None if not out.rows else (*out.result(), frame_id)


class _Rows:
    """The stamps and xyz of all blocks, in arrays sized from the file size and the first
    block's bytes a row (doubled when short): no list of parts to concatenate at the end,
    which held every value twice at once."""

    def __init__(self, fh: io.BufferedIOBase, max_rows: int) -> None:
        try:
            self.left = os.fstat(fh.fileno()).st_size - fh.tell()
        except (AttributeError, OSError, ValueError):  # not a file: grow as rows come
            self.left = 0
        self.max_rows, self.rows = max_rows, 0
        self.stamps, self.xyz = np.empty(0, dtype=np.int64), np.empty((0, 3))

    def take(self, n: int, size: int) -> tuple[np.ndarray, np.ndarray]:
        """Room for the next ``n`` rows (``size`` bytes of text); TooMany past the limit."""
        if self.rows + n > self.max_rows:
            raise TooMany()
        if self.rows + n > len(self.stamps):
            guess = int(self.left / size * n * 1.02) + n if not self.rows else 0
            room = min(max(guess, 2 * len(self.stamps), self.rows + n), self.max_rows)
            stamps, xyz = np.empty(room, dtype=np.int64), np.empty((room, 3))
            stamps[:self.rows], xyz[:self.rows] = self.stamps[:self.rows], self.xyz[:self.rows]
            self.stamps, self.xyz = stamps, xyz
        part = slice(self.rows, self.rows + n)
        self.rows += n
        return self.stamps[part], self.xyz[part]

    def result(self) -> tuple[np.ndarray, np.ndarray]:
        """The rows read; copied out when the arrays are much larger (a wrong guess)."""
        st, xyz = self.stamps[:self.rows], self.xyz[:self.rows]
        if len(self.stamps) > self.rows * 1.1 + 1024:
            return st.copy(), xyz.copy()
        return st, xyz


def _blocks(fh: io.BufferedIOBase, size: int) -> Iterator[tuple[bytearray, int]]:
    """The rest of ``fh`` as blocks of whole lines (a last line gets its b"\\n"): (buffer,
    end), the buffer holding PAD filler bytes and then the lines up to ``end``. One buffer is
    read into again and again (no copy besides the read), so a block is only valid until the
    next one is taken."""
    buf = bytearray(_FILLER + bytes(size))
    keep = 0  # bytes of an unfinished line at buf[PAD:PAD + keep]
    while True:
        if len(buf) - PAD - keep < size // 2 + 1:  # a line longer than half a block
            buf = buf[:PAD + keep] + bytearray(size + 1)
        with memoryview(buf) as view:
            got = fh.readinto(view[PAD + keep:]) or 0
        total = PAD + keep + got
        if got:
            end = buf.rfind(b"\n", PAD, total) + 1
            if not end:
                keep = total - PAD
                continue
        elif keep:
            buf[total] = 10
            end = total = total + 1
        else:
            return
        yield buf, end
        keep = total - end
        buf[PAD:PAD + keep] = buf[end:total]


def split_block(buf: bytearray, arr: np.ndarray, sep: int,
                ncols: int | None) -> tuple[np.ndarray, int]:
    """(field ends, columns): the (rows, columns) positions in ``arr`` (the block, which
    ``buf`` holds) of the delimiter or b"\\n" after every field. Every line must have
    ``ncols`` fields (the first line's number when None) and be split by the csv module (or
    str.split() for ``sep`` 32, a space) just as by a plain split; Irregular otherwise."""
    grid = None
    if sep in (32, 44):  # one comparison finds the delimiters when no other byte is as low
        # (for spaces up to '#': a quote or comment mark then fails _grid's byte check)
        low = arr.view(np.int8) <= (35 if sep == 32 else sep)
        grid = _grid(arr, np.flatnonzero(low), ncols, sep)  # None: spaces, signs, quotes,
        # control or non-ASCII bytes among the low ones: look closer
    if grid is None:
        grid = _checked_grid(buf, arr, sep, ncols)
    rows, ncols = grid.shape
    if sep != 32:  # a field over csv's size limit is a bad row there
        line_ends = grid[:, -1]
        longest = max(int(line_ends[0]) + 1 - PAD, int(np.diff(line_ends).max(initial=0)))
        if longest > csv.field_size_limit():
            raise Irregular()
    return grid, ncols


def _has(buf: bytearray, end: int, *needles: bytes) -> bool:
    return any(buf.find(n, PAD, end) >= 0 for n in needles)


def _checked_grid(buf: bytearray, arr: np.ndarray, sep: int, ncols: int | None) -> np.ndarray:
    """The grid found byte class by byte class, for blocks with spaces, signs or other seps."""
    if _has(buf, arr.size, b'"', b"#", b"\r") or int(arr.max()) > 126:
        raise Irregular()
    is_nl = arr == 10
    is_sep = arr == sep
    lines = int(np.count_nonzero(is_nl))
    control = int(np.count_nonzero(arr < 32))
    if control != lines + (int(np.count_nonzero(is_sep)) if sep < 32 else 0):
        raise Irregular()  # NUL, form feed...: the csv module treats these its own way
    grid = _grid(arr, np.flatnonzero(is_sep | is_nl), ncols, sep)
    if grid is None or len(grid) != lines:
        raise Irregular()
    return grid


def _grid(arr: np.ndarray, delims: np.ndarray, ncols: int | None,
          sep: int) -> np.ndarray | None:
    """``delims`` as (lines, ncols) when every ncols-th one ends a line and every other one
    is ``sep``, else None (the bytes are looked up at the delimiters only, not in the
    whole block)."""
    if ncols is None:
        first = np.flatnonzero(arr[delims[:4096]] == 10)
        if not first.size:
            return None
        ncols = int(first[0]) + 1
    rows, extra = divmod(delims.size, ncols)
    if extra or not rows:
        return None
    grid = delims.reshape(rows, ncols)
    seen = arr[grid]
    return grid if (seen[:, -1] == 10).all() and (seen[:, :-1] == sep).all() else None


def field_bounds(ends: np.ndarray, col: int,
                 cache: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(starts, ends) in the block of column ``col``'s fields, from split_block's ends
    (``cache`` keeps the columns already taken out, for the next field's starts)."""
    e = _column(ends, col, cache)
    if col:
        return _column(ends, col - 1, cache) + 1, e
    s = np.empty_like(e)
    s[0] = PAD
    s[1:] = _column(ends, ends.shape[1] - 1, cache)[:-1] + 1
    return s, e


def _column(ends: np.ndarray, col: int, cache: dict[int, np.ndarray]) -> np.ndarray:
    if col not in cache:
        cache[col] = np.ascontiguousarray(ends[:, col])
    return cache[col]


def _text(arr: np.ndarray, start: int, end: int) -> str:
    return arr[start:end].tobytes().decode("ascii")


def first_text(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> str | None:
    """The first field that is not blank, stripped (the frame id), or None."""
    text = _text(arr, int(starts[0]), int(ends[0])).strip()
    if text:
        return text
    filled = np.concatenate(([0], np.cumsum(arr != 32)))
    hit = np.flatnonzero(filled[ends] - filled[starts] > 0)
    return _text(arr, int(starts[hit[0]]), int(ends[hit[0]])).strip() if hit.size else None


def add_exact(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a + b in int64; Irregular where the sum leaves int64 (a bad row for in_int64)."""
    total = a + b
    if (((a > 0) & (b > 0) & (total < 0)) | ((a < 0) & (b < 0) & (total >= 0))).any():
        raise Irregular()
    return total
