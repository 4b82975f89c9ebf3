"""The streaming pose table reader: line by line into compact arrays, so a multi-GB export does
not need its size in memory; bad rows are skipped and counted with their first line numbers.
It reads every file, and is the reference the fast readers (_pose_fast) must equal."""

from __future__ import annotations

import csv
import io
import math
from array import array

import numpy as np

from ..pose_track import LoadReport, PoseTrack, sorted_track
from ._pose_layout import (
    ISO,
    Plan,
    converter,
    in_int64,
    plan_columns,
    read_header,
    unit_from_magnitude,
)


def too_many(max_rows: int) -> str:
    return (f"more than {max_rows:,} pose rows; split the file or thin it (e.g. keep every "
            "10th row) before loading")


def load_stream(text: io.TextIOWrapper, path: str, prefer: str, max_rows: int) -> PoseTrack:
    head = read_header(text)
    plan = plan_columns(head.names, prefer)
    if head.has_header:
        return _read_rows(text, head.delim, plan, path, head.lines + 1, max_rows)
    return _read_rows(_chain([head.first + "\n"], text), head.delim, plan, path, head.lines,
                      max_rows)


def _chain(first: list[str], rest: io.TextIOWrapper):  # noqa: ANN202 - a line iterator
    yield from first
    yield from rest


_BAD_ROW: list[str] = []  # a row the csv module refused (e.g. a field over its 128 KiB limit)


def _rows(reader):  # noqa: ANN001, ANN202 - csv reader -> rows
    """csv rows, with a row csv cannot split given as _BAD_ROW (skipped and counted)."""
    while True:
        try:
            yield next(reader)
        except StopIteration:
            return
        except csv.Error:
            yield _BAD_ROW


def _read_rows(lines, delim: str | None, plan: Plan, path: str, start: int,  # noqa: ANN001
               max_rows: int) -> PoseTrack:
    stamps, xs, ys, zs = array("q"), array("d"), array("d"), array("d")
    report = LoadReport()
    need = max(*plan.xyz_cols, *plan.stamp_cols) + 1
    reader = _rows(csv.reader(lines, delimiter=delim, skipinitialspace=True)) if delim else \
        (ln.split() for ln in lines)
    units = list(plan.stamp_units)
    convert = None
    sc, (xc, yc, zc) = plan.stamp_cols, plan.xyz_cols
    frame_id = None
    for offset, cells in enumerate(reader):
        line_no = start + offset
        if cells is _BAD_ROW:
            report.skip(line_no)
            continue
        if not cells or (len(cells) == 1 and not cells[0].strip()):
            continue
        if cells[0].lstrip().startswith("#"):
            continue
        if len(cells) < need:
            report.skip(line_no)
            continue
        try:
            if convert is None:
                if units[0] is None:
                    first_stamp = cells[plan.stamp_cols[0]].strip()
                    units[0] = "iso" if ISO.match(first_stamp) else \
                        unit_from_magnitude(first_stamp)
                convert = [converter(u or "s") for u in units]
            ns = convert[0](cells[sc[0]])
            if len(sc) == 2:
                ns = in_int64(ns + convert[1](cells[sc[1]]))
            x, y, z = float(cells[xc]), float(cells[yc]), float(cells[zc])
        except ValueError:
            report.skip(line_no)
            continue
        if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(z)):
            report.skip(line_no)
            continue
        if frame_id is None and plan.frame_col is not None and plan.frame_col < len(cells):
            frame_id = cells[plan.frame_col].strip() or None
        if len(stamps) >= max_rows:
            raise ValueError(too_many(max_rows))
        stamps.append(ns)
        xs.append(x)
        ys.append(y)
        zs.append(z)
    if not stamps:
        raise ValueError(f"no usable pose rows ({report.summary()})")
    xyz = np.stack([np.frombuffer(a, dtype=np.float64) for a in (xs, ys, zs)], axis=1)
    return track(np.frombuffer(stamps, dtype=np.int64), xyz, frame_id, plan, units, path, report)


def track(st: np.ndarray, xyz: np.ndarray, frame_id: str | None, plan: Plan,
          units: list[str | None], path: str, report: LoadReport) -> PoseTrack:
    """The sorted track of the rows read in file order (both readers end here)."""
    unit_note = "+".join(u or "?" for u in units)
    return sorted_track(st, xyz, plan.layout, f"{plan.stamp_source} [{unit_note}]", path,
                        frame_id, report)


