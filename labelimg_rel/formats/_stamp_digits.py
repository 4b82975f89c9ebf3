"""Stamp texts to exact int64 nanoseconds for a whole column at once, with integer arithmetic
on the digits (a float64 cannot hold 19 digits), reading each text as the streaming reader's
converter reads it: ``[-]digits[.digits]`` with the digits past the unit cut (parse_stamp),
``...e[+|-]ddd`` rounded half to even (Decimal). Columns of one shape (every fixed-format
writer: '%.9f', '%.18e', integer ns) are read by numpy's own integer parser on the digits;
others one character place at a time. Any other text goes through the converter itself."""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from ._pose_layout import NS
from .common import INT64_MAX

_P10 = np.array([10**k for k in range(20)], dtype=np.uint64)


class _Parts(NamedTuple):
    ok: np.ndarray  # the text has the form (the other fields are undefined where not)
    neg: np.ndarray
    mantissa: np.ndarray  # uint64: the digits without the point
    decimals: np.ndarray  # digits after the point
    exp: np.ndarray  # int64, 0 without an exponent
    has_e: np.ndarray


def text_stamps(texts: np.ndarray, unit: str, convert: Callable[[str], int]) -> np.ndarray:
    """int64 nanoseconds of the stamp texts (an object array of str) in ``unit``, each as
    ``convert`` gives it (ValueError for a text that is no stamp)."""
    m = None
    if unit in NS and len(texts):  # not ISO date-times
        try:
            b = texts.astype("S")
        except UnicodeEncodeError:
            b = None
        if b is not None and b.dtype.itemsize:
            m = b.view(np.uint8).reshape(len(b), b.dtype.itemsize)
    return matrix_stamps(m, len(texts), unit, convert, texts.__getitem__)


def matrix_stamps(m: np.ndarray | None, n: int, unit: str, convert: Callable[[str], int],
                  text_at: Callable[[int], str]) -> np.ndarray:
    """int64 nanoseconds of ``n`` stamp texts given as a matrix of their ASCII bytes, one row a
    text padded with NUL (None: read every text with ``convert``); ``text_at(i)`` is text i,
    asked for only where the digits are not read here."""
    out = np.zeros(n, dtype=np.int64)
    done = np.zeros(n, dtype=bool)
    if m is not None and unit in NS and n:
        parts = _one_shape(m) or _by_place(m)
        done = _nanoseconds(parts, NS[unit], out)
    for i in np.flatnonzero(~done).tolist():
        out[i] = convert(text_at(i))
    return out


def _one_shape(m: np.ndarray) -> _Parts | None:
    """The parts of texts that all have the first one's shape (its characters other than
    digits at the same places), read by numpy's integer parser; None for other columns."""
    other = (m < 48) | (m > 57)
    if not (other == other[0]).all():
        return None
    marks = np.flatnonzero(other[0])
    if not (m[:, marks] == m[0, marks]).all():
        return None
    first = _by_place(m[:1])
    if not first.ok[0]:
        return None
    row = m[0]
    e_at = next((j for j in marks.tolist() if row[j] in (101, 69)), len(row))
    digits = np.flatnonzero(~other[0])
    mant, expo = digits[digits < e_at], digits[digits > e_at]
    n = len(m)
    mantissa = _integers(m[:, mant], np.uint64)
    exp = np.zeros(n, dtype=np.int64)
    if expo.size:
        exp = _integers(m[:, expo], np.int64) * (-1 if first.exp[0] < 0 else 1)
    full = np.ones(n, dtype=bool)
    return _Parts(full, np.full(n, first.neg[0]), mantissa, np.full(n, first.decimals[0]), exp,
                  np.full(n, first.has_e[0]))


def _integers(digits: np.ndarray, dtype: type) -> np.ndarray:
    """Rows of ASCII digits as integers (numpy's parser: exact)."""
    rows = np.ascontiguousarray(digits)
    return rows.view(f"S{rows.shape[1]}").ravel().astype(dtype)


def _by_place(m: np.ndarray) -> _Parts:
    """The parts of any texts, read one character place at a time for all rows at once."""
    n, w = m.shape
    places = np.ascontiguousarray(m.T)
    neg = places[0] == 45
    mantissa = np.zeros(n, dtype=np.uint64)
    n_dig, decimals, exp, e_chars, e_seen = (np.zeros(n, dtype=np.int64) for _ in range(5))
    ok = places[0] != 0
    ended, dot, in_exp, e_neg = (np.zeros(n, dtype=bool) for _ in range(4))
    ten = np.uint64(10)
    for j in range(w):
        c = places[j]
        ended |= c == 0
        d = c - np.uint8(48)
        digit = d < 10
        live = ~ended if j else ~ended & ~neg
        mant = live & ~in_exp
        m_dig = mant & digit
        mantissa = np.where(m_dig, mantissa * ten + d, mantissa)
        n_dig += m_dig
        decimals += m_dig & dot
        is_dot = mant & (c == 46)
        is_e = mant & ((c == 101) | (c == 69))
        expo = live & in_exp
        sign = expo & (e_seen == 0) & ((c == 43) | (c == 45))
        e_neg |= sign & (c == 45)
        e_dig = expo & digit
        exp = np.where(e_dig, exp * 10 + d, exp)
        e_chars += expo & ~sign
        e_seen += expo
        ok &= ~(is_dot & dot) & ~(mant & ~digit & ~is_dot & ~is_e) & ~(expo & ~digit & ~sign)
        dot |= is_dot
        in_exp |= is_e
    ok &= (n_dig >= 1) & (n_dig <= 19) & (~in_exp | ((e_chars >= 1) & (e_chars <= 3)))
    return _Parts(ok, neg, mantissa, decimals, np.where(e_neg, -exp, exp), in_exp)


def _nanoseconds(p: _Parts, scale: int, out: np.ndarray) -> np.ndarray:
    """Fills ``out`` with the nanoseconds of the texts whose parts give an int64 (the others
    go to the converter) and returns where it did."""
    ok = p.ok.copy()
    if p.has_e.any():  # Decimal's range check: the leading digit's exponent within +-30
        digits = np.maximum(np.searchsorted(_P10, p.mantissa, side="right"), 1)
        ok &= ~p.has_e | (np.abs(p.exp - p.decimals + digits - 1) <= 30)
    k = p.exp - p.decimals + (len(str(scale)) - 1)  # value = mantissa * 10**k nanoseconds
    ok &= (k >= -19) & (k <= 18)
    up, kk = k >= 0, np.clip(k, -19, 18)
    ok &= ~up | (p.mantissa <= np.uint64(INT64_MAX) // _P10[np.where(up, kk, 0)])
    ns = np.zeros(len(ok), dtype=np.uint64)
    sel = ok & up
    ns[sel] = p.mantissa[sel] * _P10[kk[sel]]
    sel = ok & ~up
    if sel.any():
        div = _P10[-kk[sel]]
        q, r = p.mantissa[sel] // div, p.mantissa[sel] % div
        half = div // np.uint64(2)
        round_up = p.has_e[sel] & ((r > half) | ((r == half) & (q % np.uint64(2) == 1)))
        ns[sel] = q + round_up.astype(np.uint64)
    ok &= ns <= np.uint64(INT64_MAX)
    value = ns.astype(np.int64)
    out[ok] = np.where(p.neg, -value, value)[ok]
    return ok
