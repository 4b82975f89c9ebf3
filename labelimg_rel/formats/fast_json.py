"""Compact JSON, the same bytes with or without orjson (the optional [fast] extra).

orjson writes the export's JSON several times faster than the standard library; the text must
not depend on which one is installed, so the standard library is told to write characters as
they are (orjson cannot write \\u escapes), and floats are spelled as orjson spells them by
``float_json`` (the two libraries write exponents differently: ``1e-07`` against ``1e-7``).
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

try:  # the optional [fast] extra: the same JSON text, written several times faster
    import orjson as _orjson
except ImportError:  # pragma: no cover - depends on the install
    _orjson = None  # type: ignore[assignment]
FAST_JSON = _orjson is not None
# orjson 3.9+ writes '1e+16' where older releases wrote '1e16'; follow the installed one, and
# without orjson the current spelling (the same as Python's repr).
_EXP_PLUS = _orjson is None or _orjson.dumps(1e16) == b"1e+16"
_SURROGATE = re.compile("[\ud800-\udfff]")


def json_text(data: Any) -> str:
    """Compact JSON, the same text with or without orjson: characters as they are (not \\u
    escapes), except in a document holding a lone surrogate (an undecodable file name), which
    UTF-8 cannot hold. Floats are written by ``float_json``, not here (the two libraries
    spell exponents differently)."""
    if _orjson is not None:
        try:
            return _orjson.dumps(data).decode()
        except TypeError:  # orjson.JSONEncodeError: a lone surrogate, an int beyond 64 bits
            pass
    text = json.dumps(data, separators=(",", ":"), ensure_ascii=False)
    return json.dumps(data, separators=(",", ":")) if _SURROGATE.search(text) else text


def float_json(value: float) -> str:
    """A float as orjson writes it (shortest round-trip digits; plain notation from 1e-5 to
    below 1e16, else ``1.5e-7`` / ``1e+16``), null when not finite, with or without orjson
    installed."""
    if not math.isfinite(value):
        return "null"
    text = repr(float(value))
    sign = "-" if text[0] == "-" else ""
    mantissa, _, exp = text.lstrip("-").partition("e")
    whole, _, frac = mantissa.partition(".")
    digits = (whole + frac).lstrip("0")
    if not digits:
        return f"{sign}0.0"
    k = int(exp or 0) - len(frac) + len(digits) - len(digits.rstrip("0"))
    digits = digits.rstrip("0")
    point = len(digits) + k  # 10**(point - 1) <= |value| < 10**point
    if 0 <= k and point <= 16:
        return f"{sign}{digits}{'0' * k}.0"
    if 0 < point <= 16:
        return f"{sign}{digits[:point]}.{digits[point:]}"
    if -5 < point <= 0:
        return f"{sign}0.{'0' * -point}{digits}"
    rest = f".{digits[1:]}" if len(digits) > 1 else ""
    plus = "+" if _EXP_PLUS and point > 1 else ""
    return f"{sign}{digits[0]}{rest}e{plus}{point - 1}"
