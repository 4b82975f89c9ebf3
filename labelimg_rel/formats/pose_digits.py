"""The digits of pose fields, read column-wise from pose_columns' blocks with whole-word integer
arithmetic: no Python object per field, so a million rows take a few numpy passes.

Each field is fetched as up to three 8-byte words in one gather and its sign, digits and decimal
point are worked out eight characters per operation (SWAR), with constant masks when a column
has one shape (fixed-format writers: %.6f, %.18e, integer ns), else per row: when every field
has its point at one place among the first (the usual pose column: repr's 0.5003455841920648),
the digits before it are single bytes; otherwise a word from each start finds the point. A
trailing exponent (``e-05``, ``e+09``: repr and numpy.savetxt's '%.18e') is read from the last
bytes. The result is each field's digits as an integer below 2**64, its decimals and exponent;
pose_numbers makes exact values of them. Fields of any other text are marked for Python.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

WORDS = 3  # 8-byte words of a field window: longer fields go through float() or a converter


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
P10U = np.array([10**k for k in range(20)], dtype=np.uint64)
_P10_OR_0 = np.concatenate((P10U, np.zeros(5, dtype=np.uint64)))  # 10**k, 0 past 2**64


class Decimals(NamedTuple):
    """A column of fields read as ``[+|-]digits[.digits][e(+|-)DD[D]]``."""

    redo: np.ndarray | None  # fields of other text or too many digits (None: no such field)
    neg: np.ndarray  # a '-' sign
    mantissa: np.ndarray  # uint64: the digits without the point
    decimals: np.ndarray | int  # digits after the point (one int: all fields of one shape)
    exp: np.ndarray | None  # int64 exponent (0 without one); None: no field has one
    sci: np.ndarray | None  # the fields with an exponent (None: none)


def parse_decimal(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray,
                  spaces: bool = True) -> Decimals:
    """The fields ``arr[starts:ends]`` read as ``[spaces][+|-]digits[.digits][e(+|-)DD[D]]``
    with a digit at least: the digits without the point as a uint64, how many follow the
    point and the exponent. Fields of any other text or with more digits than the words hold
    are marked ``redo``, their other values then undefined. int(), float() and the stamp
    parser strip the same leading spaces (``spaces``: there may be some) and read such text as
    this number."""
    s = starts
    first = arr[s]
    if spaces and (first == 32).any():  # csv's skipinitialspace (rarely more than one space)
        s = s.copy()
        for _ in range(4):
            s += (first == 32) & (s < ends)
            first = arr[s]
    neg = first == 45
    signed = ((first - 43) & 0xFD) == 0  # '+' (43) or '-' (45)
    if signed.any():
        s = s + signed
    ends, exp, sci = _exponent(arr, ends)
    length = ends - s
    size = int(length[0])
    if bool((length == size).all()):
        width = 8 * max(1, min(WORDS, (size + 7) // 8))
        shape = _same_shape(arr[int(s[0]):int(ends[0])].tobytes(), width)
        if shape is not None:
            redo, mantissa = _read_same(_words(arr, ends, width), *shape[:4])
            return Decimals(redo, neg, mantissa, shape[4], exp, sci)
    bad, mantissa, decimals, other = _read_pointed(arr, s, ends, length)
    if other.any():  # no point among the first 8 characters: masks per row, word by word
        some = np.flatnonzero(other)
        width = 8 * max(1, min(WORDS, (int(length[some].max()) + 7) // 8))
        bad[some], mantissa[some], decimals[some] = _read_any(
            _words(arr, ends[some], width), length[some], width)
    return Decimals(bad, neg, mantissa, decimals, exp, sci)


def _words(arr: np.ndarray, ends: np.ndarray, width: int,
           out: np.ndarray | None = None) -> np.ndarray:
    """The (width / 8, rows) little-endian words of the ``width`` bytes before each end (into
    ``out`` when given)."""
    if width == 8:
        view = np.ndarray((arr.size - 7,), dtype="<u8", buffer=arr, strides=(1,))
        words = view[ends - 8].reshape(1, -1)
    else:
        view = np.ndarray((arr.size - width + 1,), dtype=f"V{width}", buffer=arr,
                          strides=(1,))
        words = view[ends - width].view("<u8").reshape(-1, width // 8).T
    if out is None:
        return words if width == 8 else words.copy()
    out[:] = words
    return out


_INDEX = _u(0x0001020304050607)  # a 0x01 byte at place j, times this: j in the top byte
# _FRACTION[k][:, b]: the k words' masks of the last b bytes of a 8k-byte window (b <= 24)
_FRACTION = {k: np.array([[_KEEP[min(max(8 * (k - j) - b, 0), 8)] for b in range(25)]
                          for j in range(k)], dtype=np.uint64) for k in (1, 2, 3)}


def _read_pointed(arr: np.ndarray, s: np.ndarray, e: np.ndarray, length: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(redo, mantissa, decimals, other) of fields ``[s, e)`` with a point among their first
    eight characters after one digit at least (repr's and most writers' coordinates): the
    digits before it come from single bytes when every field has its point at one of the
    first places (1-3 digits before it: the usual pose column), else from a word from the start
    that finds each point (its first 0x2E byte) and, shifted, holds them; up to three words
    before the end hold the digits after it, masked per row. The ``other`` fields (no such
    point) have undefined values."""
    near_end = int(s.max()) > arr.size - 8  # a word from a start would pass the end
    lead = None if near_end else _one_point_place(arr, s, length)
    a: np.ndarray | int
    if lead is None:
        first, a, other = _point_word(arr, s, near_end)
        b = length - a
        b -= 1  # digits after the point
        other |= b < 0
    else:
        a, other = lead, np.zeros(len(s), dtype=bool)
        b = length - (lead + 1)
    most = int(b.max())
    if most > 24 and not other.all():
        most = int(b[~other].max())
    k = max(1, min(WORDS, (most + 7) // 8))
    words = np.empty((k + (lead is None), len(s)), dtype=np.uint64)
    frac = _words(arr, e, 8 * k, out=words[lead is None:])
    frac ^= _ZEROS
    places = np.minimum(b.view(np.uint64), _u(24)).view(np.int64)  # (b < 0: other); an
    frac &= np.take(_FRACTION[k], places, axis=1)  # int64 index: no conversion to intp
    if lead is None:
        words[0] = first
    bad = _no_digit(words + _TO_HIGH)  # digits became 0-9 and masked bytes 0: others 0x80+
    _eight_digits(words, masked=True)
    if lead is None:
        whole = words[0]
    else:
        whole, bad_whole = _short_whole(arr, s, lead)
        bad |= bad_whole
    if most > 8 * k:  # digits past the words
        bad |= b > 8 * k
    if (most + lead if lead is not None else int((a + b).max())) > 19:  # 20 digits or
        bad |= (a + b > 19) & (whole != 0)  # more: 2**64 or more but for leading zeros
        if k == WORDS:
            bad |= frac[0] > 1843
    mantissa = frac[0]
    for part in frac[1:]:
        mantissa *= _u(10**8)
        mantissa += part
    mantissa += whole * _P10_OR_0.take(places)  # (0 past 10**19: bad unless whole is 0)
    return bad, mantissa, b, other


def _no_digit(flags: np.ndarray) -> np.ndarray:
    """The columns of (words, rows) ``flags`` with a byte's top bit set (in place)."""
    high = np.bitwise_or.reduce(flags, axis=0) if len(flags) > 1 else flags[0]
    high &= _HIGH
    return high != 0


def _one_point_place(arr: np.ndarray, s: np.ndarray, length: np.ndarray) -> int | None:
    """The place of the point (1-3) when it is the same in every field, from the first one."""
    place = arr[int(s[0]):int(s[0]) + min(4, int(length[0]))].tobytes().find(b".")
    if 1 <= place <= 3 and bool((arr[place:][s] == 46).all()) and int(length.min()) > place:
        return place
    return None


def _short_whole(arr: np.ndarray, s: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """(the ``size`` digits from ``s`` on as uint64, where one is no digit)."""
    d = arr[s] - 48  # uint8: anything but a digit ends up above 9
    bad, whole = d > 9, d.astype(np.uint64)
    for i in range(1, size):
        d = arr[i:][s] - 48
        bad |= d > 9
        whole *= _u(10)
        whole += d
    return whole, bad


def _point_word(arr: np.ndarray, s: np.ndarray, near_end: bool
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(digits before the point as a word, each made 0-9 and moved to its end, how many,
    fields with none among their first 8 characters): one word from each start."""
    view = np.ndarray((arr.size - 7,), dtype="<u8", buffer=arr, strides=(1,))
    w = view[np.minimum(s, arr.size - 8) if near_end else s]
    y = w ^ _DOTS
    dot = ~(((y & _LOW7) + _LOW7) | y | _LOW7)  # 0x80 on every '.' byte
    dot &= np.negative(dot)  # the first one
    a = (((dot >> _SH[7]) * _INDEX) >> _SH[56]).view(np.int64)  # digits before it
    other = a == 0  # (a is 0 without a point, too)
    if near_end:
        other |= s > arr.size - 8
    w ^= _ZEROS
    return w << (64 - 8 * a).view(np.uint64), a, other


def _exponent(arr: np.ndarray, ends: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """(mantissa ends, int64 exponents, fields with one) of fields ending in e+DD, e-DD or
    three digits: numpy.savetxt's '%.18e' (a whole column, read with one gather a character)
    and repr's rare 1e-05 (read from the last 8 bytes of just those fields). Other fields keep
    their ends (an 'e' elsewhere is then a bad character of the mantissa); (ends, None, None)
    when no field has an exponent."""
    base = ends - 4
    e4 = (arr[base] | 32) == 101
    if not e4.any():  # (e-100 and the like: float() and the converter read them)
        return ends, None, None
    if e4.all():  # every field ends e+DD or e-DD ('%.18e'), unless one is malformed
        sign, tens, ones = arr[1:][base], arr[2:][base] - 48, arr[3:][base] - 48
        if ((((sign - 43) & 0xFD) == 0) & (tens <= 9) & (ones <= 9)).all():  # '+' or '-'
            tens *= 10
            tens += ones
            exp = tens.astype(np.int64)
            np.negative(exp, out=exp, where=sign == 45)
            return base, exp, np.ones(len(ends), dtype=bool)
    some = np.flatnonzero(e4 | ((arr[ends - 5] | 32) == 101))
    view = np.ndarray((arr.size - 7,), dtype="<u8", buffer=arr, strides=(1,))
    tail = view[ends[some] - 8].view(np.uint8).reshape(-1, 8)  # tail[:, 7]: the last one
    d = (tail - np.uint8(48)).astype(np.int64)  # digits 0-9, anything else not
    digit = (d >= 0) & (d <= 9)
    signs = ((tail[:, 4:6] - np.uint8(43)) & np.uint8(0xFD)) == 0  # '+' (43) or '-' (45)
    two = ((tail[:, 4] | 32) == 101) & signs[:, 1] & digit[:, 6] & digit[:, 7]
    three = ((tail[:, 3] | 32) == 101) & signs[:, 0] & digit[:, 5:].all(axis=1)
    value = np.where(two, d[:, 6] * 10 + d[:, 7], d[:, 5] * 100 + d[:, 6] * 10 + d[:, 7])
    value *= np.where(np.where(two, tail[:, 5], tail[:, 4]) == 45, -1, 1)
    exp, sci = np.zeros(len(ends), dtype=np.int64), np.zeros(len(ends), dtype=bool)
    exp[some], sci[some] = np.where(two | three, value, 0), two | three
    if not sci.any():
        return ends, None, None
    ends = ends.copy()
    ends[some] -= np.where(two, 4, np.where(three, 5, 0))
    return ends, exp, sci


_Shape = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, int]
_SHAPES: dict[tuple[bytes, int], _Shape] = {}  # a file has few shapes: masks made once each


def _same_shape(text: bytes, width: int) -> _Shape | None:
    """Word masks (kept bytes, expected characters, addends that set a byte's top bit unless
    it is the expected one, bytes moved over the point: of the words up to the point's one),
    all (words, 1), and the decimals of ``text``'s shape, when it is plain: fixed-format
    writers (%.6f, %.18e, integer ns) give a whole column of one shape, checked then with
    constant masks."""
    size = len(text)
    if not (0 < size <= width and text.replace(b".", b"", 1).isdigit()):
        return None
    key = (text.translate(_EXPECT), width)
    if key not in _SHAPES:
        if len(_SHAPES) > 256:
            _SHAPES.clear()
        _SHAPES[key] = _shape_masks(text, width)
    return _SHAPES[key]


def _shape_masks(text: bytes, width: int) -> _Shape:
    """_same_shape's masks of a plain ``text``."""
    size = len(text)
    point, lead = text.find(b"."), width - size

    def masks(row: bytes) -> np.ndarray:
        return np.frombuffer(row, dtype="<u8").astype(np.uint64).reshape(-1, 1)
    expect = bytes(lead) + text.translate(_EXPECT)
    # after expect: a digit is 0-9 (+ 0x76 stays below 0x80), the point must be 0 (+ 0x7F)
    addend = bytes(lead) + text.translate(_ADDEND)
    moved = None if point < 0 else \
        masks(b"\xff" * (lead + point + 1) + bytes(size - point - 1))[:(lead + point) // 8 + 1]
    return (masks(bytes(lead) + b"\xff" * size), masks(expect), masks(addend), moved,
            0 if point < 0 else size - point - 1)


_EXPECT = bytes(46 if c == 46 else 48 for c in range(256))  # digits as '0', the point kept
_ADDEND = bytes(0x7F if c == 46 else 0x76 for c in range(256))


def _read_same(words: np.ndarray, keep: np.ndarray, expect: np.ndarray, addend: np.ndarray,
               moved: np.ndarray | None) -> tuple[np.ndarray | None, np.ndarray]:
    """(redo, mantissa) of fields of one shape: each operation does all k words at once."""
    words &= keep
    words ^= expect  # digits become 0-9, the point 0; any other byte stays above 9 (above 0)
    flags = _no_digit(words + addend)
    redo = flags if flags.any() else None
    if moved is not None:  # remove the point: the bytes before it move one place on
        before = words[:len(moved)]
        shifted = before << _SH[8]
        shifted[1:] |= before[:-1] >> _SH[56]
        shifted &= moved
        before &= ~moved
        before |= shifted
    mantissa, big = _number(_eight_digits(words, masked=True))
    return (redo if big is None else big if redo is None else redo | big), mantissa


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
