"""Exact values of the digits pose_digits reads: coordinates bit for bit as Python's float() of
the text, stamps as the streaming reader's converter gives them.

Stamps are integers of nanoseconds built from the digits (never a float). A coordinate
m * 10**-k (m the digits, at most 19, so m < 2**64) is:
- m / 10**k or m * 10**-k in float64 where both are exact doubles (m < 2**53, |k| <= 22): the
  one IEEE rounding of the operation is the rounding float() of the text does;
- else, where ``np.longdouble`` is the x87 80-bit format (x86-64 Linux), the same in it for
  |k| <= 27 (5**27 < 2**64: 10**k exact), correctly rounded to 64 bits; the conversion to
  float64 rounds again, which can differ from rounding the exact value once only when the
  first result lies exactly halfway between two doubles (its low 11 bits 10000000000): just
  those fields go through float(), as does any field on other platforms (ARM macOS, Windows:
  repr's 17 digits then cost a float() each).
Any other text goes through Python's own float() or the streaming reader's stamp converter.
"""

from __future__ import annotations

import random
from collections.abc import Callable

import numpy as np

from .common import INT64_MAX, INT64_MIN
from .pose_digits import P10U, parse_decimal

_NS_DIGITS = {"ns": 0, "us": 3, "ms": 6, "s": 9}
_P10F = np.array([float(10**k) for k in range(23)])  # exact doubles
_FITS = np.array([INT64_MAX // 10**k for k in range(19)], dtype=np.uint64)  # n * 10**k fits
_MANTISSA_MAX = np.uint64(2**53)
_EXACT_F, _EXACT_L = 22, 27  # largest k with 10**k exact in float64 / in 64-bit significands
_LOW11, _HALFWAY = np.uint64(0x7FF), np.uint64(0x400)
_ONE = np.uint64(1)


class Irregular(Exception):
    """The file needs the streaming reader."""


def _p10_long() -> np.ndarray:
    """10**k for k <= 27 as exact longdoubles: uint64 casts for k <= 19 (a Python int would go
    through a double), 5**k * 2**k above (a power-of-two scaling is exact)."""
    p = np.array([10**k for k in range(20)], dtype=np.uint64).astype(np.longdouble)
    five = np.array([5**k for k in range(20, _EXACT_L + 1)], dtype=np.uint64)
    twos = np.array([2.0**k for k in range(20, _EXACT_L + 1)]).astype(np.longdouble)
    return np.concatenate((p, five.astype(np.longdouble) * twos))


_P10L = _p10_long()


def _scaled_long(m: np.ndarray, k: np.ndarray | int,
                 lo: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(float64 of m / 10**k, where that may be off by the double rounding): |k| <= 27 (``lo``:
    the least k when known)."""
    x = m.astype(np.longdouble)
    if isinstance(k, int):
        x = x / _P10L[k] if k >= 0 else x * _P10L[-k]
    elif (int(k.min()) if lo is None else lo) >= 0:
        x /= _P10L[k]
    else:  # one of the two operations is by 1, so exact: one rounding a value
        x /= _P10L[np.maximum(k, 0)]
        x *= _P10L[np.maximum(-k, 0)]
    halfway = (x.view(np.uint64)[::2] & _LOW11) == _HALFWAY  # x86-64: significand first
    return x.astype(np.float64), halfway


def _extended_works() -> bool:
    """Whether longdouble is the x87 format laid out as _scaled_long reads it (16 bytes, the
    64-bit significand first) and rounds as it expects: checked on known values, a value exactly
    halfway between two doubles and random 17-19 digit decimals against float()."""
    info = np.finfo(np.longdouble)
    if info.nmant != 63 or info.nexp != 15 or np.dtype(np.longdouble).itemsize != 16:
        return False
    if np.array([1.5], dtype=np.longdouble).view(np.uint64)[0] != np.uint64(0xC000000000000000):
        return False
    rng = random.Random(0)
    cases = [(90071992547409930, 1), (1, 1), (3, 27), (18446744073709551615, 19),
             (12345678901234567, -27)]
    cases += [(rng.randrange(10**16, 10**19), rng.randrange(-27, 28)) for _ in range(64)]
    m = np.array([c[0] for c in cases], dtype=np.uint64)
    k = np.array([c[1] for c in cases], dtype=np.int64)
    got, halfway = _scaled_long(m, k)
    want = [float(f"{a}e{-b}") for a, b in cases]
    if not halfway[0] or got[1] != 0.1:  # 2**53 + 1 is halfway; precision control 64 bits
        return False
    return all(bool(h) or float(g) == w for g, h, w in zip(got, halfway, want, strict=True))


EXTENDED = _extended_works()  # else the float64 path alone (ARM macOS, Windows)


def _either(a: np.ndarray | None, b: np.ndarray) -> np.ndarray:
    return b if a is None else a | b


def float_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray,
                 spaces: bool = True) -> np.ndarray:
    """float() of every field, bit for bit; Irregular when one is not a finite number.
    ``spaces``: a field may start with spaces (csv's skipinitialspace)."""
    redo, neg, mantissa, decimals, exp, _sci = parse_decimal(arr, starts, ends, spaces)
    k = decimals if exp is None else decimals - exp
    values, inexact = _scaled(mantissa, k)
    if inexact is not None:
        redo = _either(redo, inexact)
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


def _scaled(m: np.ndarray, k: np.ndarray | int) -> tuple[np.ndarray, np.ndarray | None]:
    """(m / 10**k as float64, the values that need float() or None), by the cheapest exact
    path that holds for the whole column: float64, else longdouble, else each where it holds."""
    lo, hi = (k, k) if isinstance(k, int) else (int(k.min()), int(k.max()))
    if -_EXACT_F <= lo and hi <= _EXACT_F and m.max() < _MANTISSA_MAX:
        return _scaled_double(m, k), None
    if EXTENDED and -_EXACT_L <= lo and hi <= _EXACT_L:
        return _scaled_long(m, k, lo)
    kk = np.broadcast_to(np.asarray(k, dtype=np.int64), m.shape)
    values = _scaled_double(m, np.clip(kk, -_EXACT_F, _EXACT_F))
    redo = (m >= _MANTISSA_MAX) | (np.abs(kk) > _EXACT_F)
    if EXTENDED:
        some = np.flatnonzero(redo & (np.abs(kk) <= _EXACT_L))
        values[some], redo[some] = _scaled_long(m[some], kk[some])
    return values, redo


def _scaled_double(m: np.ndarray, k: np.ndarray | int) -> np.ndarray:
    """m / 10**k in float64 (exact operands: |k| <= 22, m < 2**53 where it matters)."""
    values = m.astype(np.float64)
    if isinstance(k, int):
        if k > 0:
            values /= _P10F[k]
        elif k < 0:
            values *= _P10F[-k]
    elif k.min() >= 0:
        values /= _P10F[k]
    else:  # one of the two operations is by 1, so exact
        values /= _P10F[np.maximum(k, 0)]
        values *= _P10F[np.maximum(-k, 0)]
    return values


def stamp_column(arr: np.ndarray, starts: np.ndarray, ends: np.ndarray, unit: str,
                 convert: Callable[[str], int], spaces: bool = True) -> np.ndarray:
    """Exact int64 nanoseconds of every field in ``unit``, equal to what ``convert`` (the
    streaming reader's converter) gives: plain ``[-]whole[.frac]`` text with no more decimals
    than the unit has below ns is whole * 10**digits + frac as integers; with an exponent
    (evo's '%.18e' seconds) the digits times a power of ten, rounded half to even below a ns as
    parse_stamp's Decimal does; other fields go through ``convert`` itself. Irregular when a
    field is no stamp."""
    redo, neg, mantissa, decimals, exp, sci = parse_decimal(arr, starts, ends, spaces)
    digits = _NS_DIGITS.get(unit)
    if digits is None:  # ISO date-times
        redo = np.ones(len(mantissa), dtype=bool)
    else:
        mantissa, over = _nanoseconds(mantissa, decimals, exp, sci, digits)
        if over.any():
            redo = _either(redo, over)
    values = mantissa.view(np.int64)
    if neg.any():
        np.negative(values, out=values, where=neg)
    if redo is not None and redo.any():
        rest = np.flatnonzero(redo)
        try:
            for i, s, e in zip(rest.tolist(), starts[rest].tolist(), ends[rest].tolist(),
                               strict=True):
                values[i] = convert(arr[s:e].tobytes().decode("ascii"))
        except (ValueError, OverflowError):
            raise Irregular() from None
    assert values.min(initial=0) >= INT64_MIN
    return values


def _nanoseconds(m: np.ndarray, decimals: np.ndarray | int, exp: np.ndarray | None,
                 sci: np.ndarray | None, digits: int) -> tuple[np.ndarray, np.ndarray]:
    """(m * 10**-k as ns, where that is not what the converter gives): decimals below a ns
    are cut by parse_stamp in plain text (left to it) and rounded half to even with an
    exponent (as its Decimal does); any shift past 10**18 or result past int64 is left to it."""
    cut = decimals - digits if exp is None else decimals - exp - digits  # decimals below ns
    over: np.ndarray | bool
    if isinstance(cut, int):
        over = cut > 0
    elif sci is not None and sci.all() and cut.min() == cut.max():  # '%.18e', one decade
        cut = int(cut[0])
        if 0 < cut <= 18:
            m, cut = _round_half_even(m, cut), 0
        over = not -18 <= cut <= 0
    else:
        over = cut > 0
        if sci is not None:
            over = (over & ~sci) | (cut > 18) | (cut < -18)
            halve = np.flatnonzero(sci & (cut > 0) & (cut <= 18))
            if halve.size:
                m[halve] = _round_half_even(m[halve], cut[halve])
    shift = min(max(-cut, 0), 18) if isinstance(cut, int) else np.clip(-cut, 0, 18)
    past = (m > _FITS[shift]) | over
    if isinstance(shift, np.ndarray) or shift:
        m *= P10U[shift]
    return m, past


def _round_half_even(m: np.ndarray, cut: np.ndarray | int) -> np.ndarray:
    """m / 10**cut rounded half to even (1 <= cut <= 18), in uint64."""
    p = P10U[cut]
    q = m // p
    r = m - q * p
    half = p >> _ONE
    return q + ((r > half) | ((r == half) & (q & _ONE).astype(bool)))


