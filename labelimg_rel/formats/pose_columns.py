"""Column reading of regular pose tables with numpy: the fast path of ``poses.load_poses``.

Fast because no Python object is made per field: a block of whole lines is split by one pass
that finds every delimiter, each needed field is fetched as up to three 8-byte words in one
gather, and its sign, digits and decimal point are worked out with whole-word integer
arithmetic (SWAR: eight characters per operation), with constant masks when a column has one
shape (fixed-format writers: %.6f, integer ns), else with masks per row. Exact because stamps
are integers of nanoseconds built from the digits (never a float), and a coordinate is
float(mantissa) / 10**decimals only where both are exact doubles (mantissa < 2**53, decimals
<= 22), in which case the one IEEE rounding of the division is the rounding float() of the
text does; any other field goes through Python's own float() or the streaming reader's stamp
converter. Anything the streaming reader would treat row by row (quotes, comments, blank or
short rows, a bad value, control or non-ASCII bytes) makes the block irregular: the caller
then reads the whole file with the streaming reader, which skips and counts bad rows with
their line numbers. Memory: one block of text and the result arrays, sized from the file.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Iterator

import numpy as np

from .common import INT64_MAX, INT64_MIN

BLOCK = 1 << 20  # bytes of rows per numpy pass: memory stays bounded for any file size
PAD = 32  # bytes before each block, so that a field's word window never starts before it
_FILLER = b"A" * PAD  # no delimiter, digit, control or special character: never a field
WORDS = 3  # 8-byte words of a field window: longer fields go through float() or a converter
_NS_DIGITS = {"ns": 0, "us": 3, "ms": 6, "s": 9}


def _u(value: int) -> np.uint64:
    return np.uint64(value)


def _rep(byte: int) -> np.uint64:
    return _u(byte * 0x0101010101010101)


_ONE, _ONES, _HIGH, _LOW7 = _u(1), _rep(0x01), _rep(0x80), _rep(0x7F)
_DOTS, _ZEROS, _TO_HIGH = _rep(0x2E), _rep(0x30), _rep(0x76)  # (byte ^ '0') + 0x76 >= 0x80:
# the byte is no digit (ASCII bytes only, so no carry crosses into the next byte)
_SH = {n: _u(n) for n in (1, 7, 8, 16, 32, 56)}
# _KEEP[o]: the bytes after the first o of a word (little-endian: the later characters)
_KEEP = np.array([(2**64 - 1) ^ ((1 << 8 * o) - 1) for o in range(9)], dtype=np.uint64)
_P10F = np.array([float(10**k) for k in range(8 * WORDS + 1)])  # exact up to 10**22
_P10U = np.array([10**k for k in range(19)], dtype=np.uint64)
_FITS = np.array([INT64_MAX // 10**k for k in range(19)], dtype=np.uint64)  # n * 10**k fits
_MANTISSA_MAX = _u(2**53)


class Irregular(Exception):
    """The file needs the streaming reader."""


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
        # (for spaces up to '#': a quote or comment mark then fails the count, as below)
        low = arr.view(np.int8) <= (35 if sep == 32 else sep)
        grid = _grid(arr, np.flatnonzero(low), ncols)
        if grid is not None and np.count_nonzero(arr == sep) != grid.size - len(grid):
            grid = None  # spaces, signs, quotes, control or non-ASCII bytes: look closer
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
    grid = _grid(arr, np.flatnonzero(is_sep | is_nl), ncols)
    if grid is None or len(grid) != lines:
        raise Irregular()
    return grid


def _grid(arr: np.ndarray, delims: np.ndarray, ncols: int | None) -> np.ndarray | None:
    """``delims`` as (lines, ncols) when every ncols-th one ends a line, else None."""
    if ncols is None:
        first = np.flatnonzero(arr[delims[:4096]] == 10)
        if not first.size:
            return None
        ncols = int(first[0]) + 1
    rows, extra = divmod(delims.size, ncols)
    if extra or not rows:
        return None
    grid = delims.reshape(rows, ncols)
    return grid if (arr[grid[:, -1]] == 10).all() else None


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


def float_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray,
                 spaces: bool = True) -> np.ndarray:
    """float() of every field, bit for bit; Irregular when one is not a finite number.
    ``spaces``: a field may start with spaces (csv's skipinitialspace)."""
    redo, neg, mantissa, decimals = parse_decimal(arr, starts, ends, spaces)
    if mantissa.max() >= _MANTISSA_MAX:  # more than 15 digits: rare in fixed formats
        redo = _either(redo, mantissa >= _MANTISSA_MAX)
    if isinstance(decimals, int):
        if decimals > 22:
            redo = np.ones(len(mantissa), dtype=bool)
    elif decimals.max() > 22:
        redo = _either(redo, decimals > 22)
    values = mantissa.astype(np.float64)
    if not isinstance(decimals, int) or decimals:
        values /= _P10F[np.minimum(decimals, 22)]
    if neg.any():
        np.negative(values, out=values, where=neg)
    if redo is not None and redo.any():
        rest, text = np.flatnonzero(redo), arr.data  # ASCII: float() reads it as the str
        try:
            exact = np.array([float(text[s:e]) for s, e in
                              zip(starts[rest].tolist(), ends[rest].tolist(), strict=True)])
        except ValueError:
            raise Irregular() from None
        if not np.isfinite(exact).all():
            raise Irregular()
        values[rest] = exact
    return values


def stamp_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray, unit: str,
                 convert: Callable[[str], int], spaces: bool = True) -> np.ndarray:
    """Exact int64 nanoseconds of every field in ``unit``, equal to what ``convert`` (the
    streaming reader's converter) gives: plain ``[-]whole[.frac]`` text with no more decimals
    than the unit has below ns is whole * 10**digits + frac as integers; other fields go
    through ``convert`` itself. Irregular when a field is no stamp."""
    redo, neg, mantissa, decimals = parse_decimal(arr, starts, ends, spaces)
    digits = _NS_DIGITS.get(unit)
    if digits is None:  # ISO date-times
        redo, shift = np.ones(len(mantissa), dtype=bool), np.zeros_like(mantissa)
    else:
        shift = np.clip(digits - decimals, 0, 18)
        over = (decimals > digits) | (mantissa > _FITS[shift])
        if over.any():
            redo = _either(redo, over)
    if isinstance(shift, np.ndarray) or shift:
        mantissa *= _P10U[shift]
    values = mantissa.view(np.int64)
    if neg.any():
        np.negative(values, out=values, where=neg)
    if redo is not None and redo.any():
        rest = np.flatnonzero(redo)
        try:
            for i, s, e in zip(rest.tolist(), starts[rest].tolist(), ends[rest].tolist(),
                               strict=True):
                values[i] = convert(_text(arr, s, e))
        except (ValueError, OverflowError):
            raise Irregular() from None
    assert values.min(initial=0) >= INT64_MIN
    return values


def _either(a: np.ndarray | None, b: np.ndarray) -> np.ndarray:
    return b if a is None else a | b


def parse_decimal(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray, spaces: bool = True
                  ) -> tuple[np.ndarray | None, np.ndarray, np.ndarray, np.ndarray | int]:
    """(redo, negative, mantissa, decimals) of the fields ``arr[starts:ends]`` read as
    ``[spaces][+|-]digits[.digits]`` with a digit at least: the digits without the point as a
    uint64 and how many follow the point (one int when all fields have the same shape).
    ``redo`` marks (None: no) fields of any other text or with more digits than the words
    hold, whose other values are then undefined. int(), float() and the stamp parser strip
    the same leading spaces (``spaces``: there may be some) and read such text as this number."""
    s = starts
    first = arr[s]
    if spaces and (first == 32).any():  # csv's skipinitialspace (rarely more than one space)
        s = s.copy()
        for _ in range(4):
            s += (first == 32) & (s < ends)
            first = arr[s]
    neg = first == 45
    signed = neg | (first == 43)
    if signed.any():
        s = s + signed
    length = ends - s
    size = int(length[0])
    same = bool((length == size).all())
    k = max(1, min(WORDS, ((size if same else int(length.max())) + 7) // 8))
    width = 8 * k
    if k == 1:
        view = np.ndarray((arr.size - 7,), dtype="<u8", buffer=arr, strides=(1,))
        words = view[ends - 8].reshape(1, -1)
    else:
        view = np.ndarray((arr.size - width + 1,), dtype=f"V{width}", buffer=arr, strides=(1,))
        words = view[ends - width].view("<u8").reshape(-1, k).T.copy()
    shape = _same_shape(arr[int(s[0]):int(ends[0])].tobytes(), width) if same else None
    if shape is None:
        bad, mantissa, decimals = _read_any(words, length, width)
        return bad, neg, mantissa, decimals
    redo, mantissa = _read_same(words, *shape[:4])
    return redo, neg, mantissa, shape[4]


def _same_shape(text: bytes, width: int
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, int] | None:
    """Word masks (kept bytes, expected characters, addends that set a byte's top bit unless
    it is the expected one, bytes moved over the point), all (k, 1), and the decimals of
    ``text``'s shape, when it is plain: fixed-format writers (%.6f, %.9f, integer ns) give a
    whole column of one shape, checked then with constant masks."""
    size = len(text)
    if not (0 < size <= width and text.replace(b".", b"", 1).isdigit()):
        return None
    point, lead = text.find(b"."), width - size

    def masks(row: bytes) -> np.ndarray:
        return np.frombuffer(row, dtype="<u8").astype(np.uint64).reshape(-1, 1)
    expect = bytes(lead) + text.translate(_EXPECT)
    # after expect: a digit is 0-9 (+ 0x76 stays below 0x80), the point must be 0 (+ 0x7F)
    addend = bytes(lead) + text.translate(_ADDEND)
    moved = None if point < 0 else masks(b"\xff" * (lead + point + 1) + bytes(size - point - 1))
    return (masks(bytes(lead) + b"\xff" * size), masks(expect), masks(addend), moved,
            0 if point < 0 else size - point - 1)


_EXPECT = bytes(46 if c == 46 else 48 for c in range(256))  # digits as '0', the point kept
_ADDEND = bytes(0x7F if c == 46 else 0x76 for c in range(256))


def _read_same(words: np.ndarray, keep: np.ndarray, expect: np.ndarray, addend: np.ndarray,
               moved: np.ndarray | None) -> tuple[np.ndarray | None, np.ndarray]:
    """(redo, mantissa) of fields of one shape: each operation does all k words at once."""
    words &= keep
    words ^= expect  # digits become 0-9, the point 0; any other byte stays above 9 (above 0)
    flags = words + addend
    flags &= _HIGH
    redo = np.any(flags, axis=0) if flags.any() else None
    if moved is not None:  # remove the point: the bytes before it move one place on
        shifted = words << _SH[8]
        shifted[1:] |= words[:-1] >> _SH[56]
        shifted &= moved
        words &= ~moved
        words |= shifted
    mantissa, big = _number(_eight_digits(words, masked=True))
    return (redo if big is None else _either(redo, big)), mantissa


def _read_any(words: np.ndarray, length: np.ndarray,
              width: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(redo, mantissa, decimals) of fields of any shape: masks per row, word by word."""
    k = len(words)
    bad = length > width
    outside = np.clip(width - length, 0, width)
    dots, count = [], np.zeros(len(length), dtype=np.uint64)
    for j, w in enumerate(words):
        keep = _KEEP[np.clip(outside - 8 * j, 0, 8)]
        w &= keep  # the bytes before the field (the previous fields) become 0
        y = w ^ _DOTS
        dot = ~(((y & _LOW7) + _LOW7) | y | _LOW7)  # 0x80 on every '.' byte, 0 elsewhere
        other = (((w ^ _ZEROS) + _TO_HIGH) & _HIGH) & keep  # 0x80 on every non-digit byte
        bad |= other != dot
        count += ((dot >> _SH[7]) * _ONES) >> _SH[56]
        dots.append(dot)
    bad |= (count > 1) | (length - count.view(np.int64) < 1)
    # Remove the point: the bytes before it move one place on (the bytes after it stay).
    before, later = [], np.zeros(len(length), dtype=np.uint64)
    for j in reversed(range(k)):
        here = np.negative((dots[j] != 0).astype(np.uint64))  # all ones: the point is here
        before.append((((dots[j] << _SH[1]) - _ONE) & here) | later)
        later |= here
    before.reverse()
    placed = np.zeros(len(length), dtype=np.uint64)  # bytes up to and with the point
    carry = np.zeros(len(length), dtype=np.uint64)
    for j, w in enumerate(words):
        move = before[j]
        moved = ((w << _SH[8]) | carry) & move
        carry = w >> _SH[56]
        w &= ~move
        w |= moved
        placed += ((move & _ONES) * _ONES) >> _SH[56]
    mantissa, big = _number(_eight_digits(words))
    decimals = np.where(later != 0, width - placed.view(np.int64), 0)
    return (bad if big is None else bad | big), mantissa, decimals


def _number(parts: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """(value, too big or None) of (k, rows) 8-digit parts, first the highest; the first of
    three must be < 1844: 19 digits at most, so that the value fits in 64 bits."""
    value = parts[0]
    if len(parts) == 1:
        return value, None
    big = value > 1843 if len(parts) == WORDS else None
    for part in parts[1:]:
        value *= _u(10**8)
        value += part
    return value, (big if big is not None and big.any() else None)


def _eight_digits(w: np.ndarray, masked: bool = False) -> np.ndarray:
    """``w`` made, in place, the 8-digit numbers of its words of digit characters (0 bytes
    count as '0'; ``masked``: digit values 0-9 already), first character in the lowest byte:
    pairs, then quads, then the eight, by multiply and shift."""
    for step, (mask, factor, shift) in enumerate(_SWAR):
        if step or not masked:
            w &= mask
        w *= factor
        w >>= shift
    return w


_SWAR = [(_rep(0x0F), _u(10 * 256 + 1), _SH[8]),
         (_u(0x00FF00FF00FF00FF), _u(100 * 65536 + 1), _SH[16]),
         (_u(0x0000FFFF0000FFFF), _u(10000 * 2**32 + 1), _SH[32])]
