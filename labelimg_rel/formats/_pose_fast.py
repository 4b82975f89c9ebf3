"""The fast pose table readers' shared front: what the file's layout is and whether it is plain
enough for a library's CSV parser, then pyarrow's CSV reader (the ``[fast]`` extra; fastest),
pandas' C parser next. Either gives the streaming reader's track to the bit, or None: a file that
is small (under MIN_BYTES), not plain (a quote or comment mark, a row a library splits otherwise,
a value it refuses, a non-finite value) or met with neither library installed is then read by
the streaming reader, which skips and counts bad rows by line number.
"""

from __future__ import annotations

import codecs
import csv
import io
import os
from dataclasses import dataclass
from importlib import import_module

import numpy as np

from ..pose_track import LoadReport, PoseTrack
from ._pose_layout import ISO, NS, Plan, plan_columns, read_header, unit_from_magnitude
from ._pose_stream import track
from .common import INT64_MAX

# Importing a CSV library takes about as long as the streaming reader takes for 16 MB (~90 000
# rostopic rows): smaller files, the many a command or the window opens, are read without one.
MIN_BYTES = 16 << 20
# The readers tried in turn (module names under formats/); a missing library is skipped.
BACKENDS = ("_pose_arrow", "_pose_pandas")
_HEAD = 1 << 16  # bytes read to find the header and the first row
_SCAN = 1 << 22  # bytes read a block when looking for marks
_INT = frozenset(b"0123456789-")

# (stamps, xyz, frame id) of every row in file order
Rows = tuple[np.ndarray, np.ndarray, str | None]


@dataclass
class Layout:
    """What a backend needs to read the rows: where they start, how they are split, which
    columns hold what, and how each stamp column is read."""

    start: int  # byte offset of the first row
    delim: str | None  # None: runs of whitespace
    width: int  # cells in the first row
    plan: Plan
    units: list[str | None]
    as_int: list[bool]  # stamp columns read as int64 (exact) rather than as text
    frame_id: str | None  # the first row's frame id (the streaming reader's rule)


def load_fast(fh: io.BufferedReader, path: str, prefer: str, max_rows: int) -> PoseTrack | None:
    """The track read by the first backend that reads the file, or None (small, not plain, or
    no library installed): the streaming reader then reads it."""
    try:
        if os.fstat(fh.fileno()).st_size < MIN_BYTES:
            return None
    except (AttributeError, OSError, ValueError):
        return None
    lay: Layout | None = None
    for name in BACKENDS:
        module = import_module(f".{name}", __package__)
        if not module.available():
            continue
        if lay is None:
            lay = _layout(fh, prefer)
            if lay is None:
                return None
        got = module.read(fh, lay, max_rows, path)
        if got is not None:
            st, xyz, frame_id = got
            return track(st, xyz, frame_id, lay.plan, lay.units, path, LoadReport())
    return None


def _layout(fh: io.BufferedReader, prefer: str) -> Layout | None:
    """The file's layout from its first block, or None where the streaming reader must read
    it (a header it names the problem of, an odd first row)."""
    head = fh.read(_HEAD)
    bom = 3 if head.startswith(codecs.BOM_UTF8) else 0
    cut = head.rfind(b"\n")
    if cut < 0 or not head[bom:cut].isascii() or b"\r" in head[:cut]:
        return None
    lines = [line + "\n" for line in head[bom:cut].decode("ascii").split("\n")]
    try:
        h = read_header(iter(lines))
        plan = plan_columns(h.names, prefer)
    except ValueError:
        return None  # the streaming reader gives the reason
    skip = h.lines if h.has_header else h.lines - 1
    first = next((ln for ln in lines[skip:] if ln.strip()), None)
    if first is None:
        return None
    cells = next(csv.reader([first], delimiter=h.delim, skipinitialspace=True)) if h.delim \
        else first.split()
    if len(cells) <= max(*plan.xyz_cols, *plan.stamp_cols):
        return None
    start = bom + sum(map(len, lines[:skip]))
    frame_id = None
    if plan.frame_col is not None and plan.frame_col < len(cells):
        frame_id = cells[plan.frame_col].strip() or None
    units: list[str | None] = list(plan.stamp_units)
    if units[0] is None:  # as the streaming reader: the unit from the first row's magnitude
        text = cells[plan.stamp_cols[0]].strip()
        units[0] = "iso" if ISO.match(text) else unit_from_magnitude(text)
    as_int = [units[k] != "iso" and bool(cells[c].strip()) and set(cells[c].strip().encode())
              <= _INT for k, c in enumerate(plan.stamp_cols)]
    return Layout(start, h.delim, len(cells), plan, units, as_int, frame_id)


def has_bytes(fh: io.BufferedReader, start: int, needles: tuple[bytes, ...]) -> bool:
    """Whether the file from ``start`` holds any of ``needles`` (the backends' marks of a file
    the streaming reader splits otherwise). Read a block at a time, never memory-mapped: a file
    truncated by another program while mapped ends the process with SIGBUS."""
    fh.seek(start)
    tail = b""
    longest = max(map(len, needles))
    while block := fh.read(_SCAN):
        block = tail + block
        if any(n in block for n in needles):
            return True
        tail = block[-(longest - 1):] if longest > 1 else b""
    return False


def is_ascii(fh: io.BufferedReader, start: int) -> bool:
    """Whether the file from ``start`` is all ASCII (read a block at a time)."""
    fh.seek(start)
    while block := fh.read(_SCAN):
        if not block.isascii():
            return False
    return True


def sum_stamps(columns: list[np.ndarray | None]) -> np.ndarray | None:
    """The rows' nanoseconds from each stamp column's (secs + nsecs); None where a column
    could not be read or a sum leaves int64 (a bad row there)."""
    total = None
    for ns in columns:
        if ns is None:
            return None
        if total is None:
            total = ns
            continue
        s = total + ns
        if (((total > 0) & (ns > 0) & (s < 0)) | ((total < 0) & (ns < 0) & (s >= 0))).any():
            return None
        total = s
    return total


def scaled(values: np.ndarray, unit: str | None) -> np.ndarray | None:
    """Integer stamps in ``unit`` as int64 nanoseconds; None where that leaves int64 (a bad row
    for in_int64)."""
    scale = NS[unit or "s"]
    if scale == 1:
        return values
    limit = INT64_MAX // scale
    if ((values > limit) | (values < -limit)).any():
        return None
    return values * scale


def first_text(values: list[object]) -> str | None:
    """The first field that is not blank, stripped (the frame id), or None."""
    for value in values:
        if isinstance(value, str) and value.strip():
            return value.strip()
    return None
