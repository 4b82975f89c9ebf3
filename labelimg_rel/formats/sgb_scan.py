"""Where each image's entry lies in SGB's ``custom_prediction.json``, found without parsing.

The file is one object, ``{"<index>": {"bbox": [[...]], ..., "rel_all_scores": [[...]]}, ...}``:
each entry holds lists of numbers only, so it ends at the first ``}`` after its ``{``. Finding
those spans reads the bytes at memchr speed; parsing them (7 million numbers for 10,000
frames) is what takes the time, and the window needs one frame at a time. Anything laid out
otherwise gives None, and the caller parses the whole file (which names what is wrong).
"""

from __future__ import annotations

import re

_OPEN = re.compile(rb"\s*\{")
_EMPTY = re.compile(rb"\s*\}\s*\Z")
_KEY = re.compile(rb'\s*"(\d+)"\s*:\s*\{')
_NEXT = re.compile(rb"\s*([,}])")
_END = re.compile(rb"\s*\Z")
BOM = b"\xef\xbb\xbf"


def sgb_spans(data: bytes) -> dict[str, tuple[int, int]] | None:
    """Index -> (start, end) byte span of its entry (``data[start:end]`` is its JSON object);
    a repeated index keeps its last entry, as a JSON parser does. None unless ``data`` is
    laid out as SGB writes it (first entry with ``bbox`` and ``rel_pairs``)."""
    opened = _OPEN.match(data, len(BOM) if data.startswith(BOM) else 0)
    if opened is None:
        return None
    pos = opened.end()
    if _EMPTY.match(data, pos):
        return {}
    spans: dict[str, tuple[int, int]] = {}
    while True:
        key = _KEY.match(data, pos)
        if key is None:
            return None
        start = key.end() - 1
        end = data.find(b"}", start)
        if end < 0 or data.find(b"{", start + 1, end) >= 0:
            return None  # truncated, or an entry holding an object: not SGB's layout
        if not spans and (data.find(b'"bbox"', start, end) < 0
                          or data.find(b'"rel_pairs"', start, end) < 0):
            return None
        spans[key.group(1).decode("ascii")] = (start, end + 1)
        sep = _NEXT.match(data, end + 1)
        if sep is None:
            return None
        pos = sep.end()
        if sep.group(1) == b"}":
            return spans if _END.match(data, pos) else None
