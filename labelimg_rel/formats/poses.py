"""Robot pose files: every layout users have, recognised from the header, never asked for.

Layouts: ``rostopic echo -p`` CSV (PoseStamped, TransformStamped, Odometry, Kortex base feedback),
bagpy CSV, rosbags / ROS 2 CSV (``sec``/``nanosec``), TUM trajectories, EuRoC ground truth and plain
``timestamp,x,y,z``. Stamps become int64 nanoseconds parsed from the text (a float64 cannot hold
19 digits). The unit comes from the column name first and the magnitude second. The header stamp
is preferred over the bag record time; ``stamp="record"`` picks the other.

The file is streamed line by line into compact arrays, so a multi-GB export does not need its
size in memory; bad rows are skipped and counted with their first line numbers.
"""

from __future__ import annotations

import codecs
import csv
import datetime as _dt
import io
import math
import os
import re
import stat
from array import array
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from decimal import ROUND_HALF_EVEN, Decimal, InvalidOperation

import numpy as np

from ..errors import AnnotationFileError
from . import pose_columns
from .common import INT64_MAX, INT64_MIN

NS = {"ns": 1, "us": 1_000, "ms": 1_000_000, "s": 1_000_000_000}
UNNAMED_INDEX = ("", "unnamed: 0", "index")
# 32 bytes a row in memory: 50 M rows (a 4 GB rostopic export, ~14 h at 1 kHz) is 1.6 GB.
MAX_ROWS = 50_000_000
FIRST_BAD_LINES = 5

# Position column name endings (normalised names), most specific first, with the layout they mark.
_POSITION_PATTERNS: list[tuple[str, str]] = [
    ("pose.pose.position.{a}", "odometry"),
    ("transform.translation.{a}", "transform"),
    ("pose.position.{a}", "pose"),
    ("base.tool_pose_{a}", "kortex"),
    ("p_rs_r_{a}", "euroc"),
    ("position.{a}", "position"),
    ("t{a}", "tum"),
    ("{a}", "plain"),
]


@dataclass
class LoadReport:
    rows: int = 0
    skipped: int = 0
    first_skipped_lines: list[int] = field(default_factory=list)
    duplicates: int = 0
    unsorted: int = 0

    def skip(self, line_no: int) -> None:
        self.skipped += 1
        if len(self.first_skipped_lines) < FIRST_BAD_LINES:
            self.first_skipped_lines.append(line_no)

    def summary(self) -> str:
        parts = [f"{self.rows} poses"]
        if self.skipped:
            parts.append(f"{self.skipped} bad rows skipped (first at lines "
                         f"{', '.join(map(str, self.first_skipped_lines))})")
        if self.duplicates:
            parts.append(f"{self.duplicates} duplicate stamps dropped")
        if self.unsorted:
            parts.append(f"{self.unsorted} rows out of order (sorted)")
        return ", ".join(parts)


@dataclass
class PoseTrack:
    stamps_ns: np.ndarray  # int64, sorted, unique
    xyz: np.ndarray  # float64 (N, 3)
    layout: str
    stamp_source: str  # which column(s) gave the stamps
    source: str
    frame_id: str | None = None
    report: LoadReport = field(default_factory=LoadReport)

    def __len__(self) -> int:
        return len(self.stamps_ns)


def normalise(name: str) -> str:
    name = name.strip().lower().lstrip("%#").strip()
    return name[len("field."):] if name.startswith("field.") else name


def _unit_from_name(raw: str) -> str | None:
    n = raw.strip().lower()
    m = re.search(r"\[(ns|us|µs|ms|s)\]", n)
    if m:
        return {"µs": "us"}.get(m.group(1), m.group(1))
    if n.endswith(("nsecs", "nanosec", "_ns")) or n == "%time":
        return "ns"  # rostopic's %time is nanoseconds (bagpy's Time is seconds: by magnitude)
    if n.endswith(("secs", ".sec", "_s")):
        return "s"
    return None


def _unit_from_magnitude(text: str) -> str:
    """Epoch stamps: 10 integer digits are seconds, 13 ms, 16 us, 19 ns (``1.65e+09`` has 10:
    evo and numpy.savetxt write every number that way)."""
    value = _scientific(text.strip()) if "e" in text.lower() else None
    if value is not None:
        digits = max(value.adjusted() + 1, 1)
    else:
        digits = len(text.split(".")[0].lstrip("-+"))
    return "s" if digits <= 11 else ("ms" if digits <= 14 else ("us" if digits <= 17 else "ns"))


def in_int64(ns: int) -> int:
    """``ns`` unchanged, or ValueError (a bad row) when numpy's int64 cannot hold it."""
    if not INT64_MIN <= ns <= INT64_MAX:
        raise ValueError("stamp out of the int64 range")
    return ns


def _scientific(text: str) -> Decimal | None:
    """The exact decimal value of ``1.65e+09``-style text; None when it is no finite number
    or its exponent is beyond any stamp (a 1e999999 must not become a huge int)."""
    try:
        value = Decimal(text)
    except InvalidOperation:
        return None
    return value if value.is_finite() and abs(value.adjusted()) <= 30 else None


def parse_stamp(text: str, unit: str) -> int:
    """Exact integer nanoseconds from a decimal string in ``unit`` (no float rounding).

    ValueError for anything that is not a stamp, including one beyond the int64 range."""
    text = text.strip()
    if not text:
        raise ValueError("empty stamp")
    if "e" in text.lower():  # evo's TUM files: '1.650000000009999990e+09', exact as written
        value = _scientific(text)
        if value is None:
            raise ValueError(text[:40])
        return in_int64(int((value * NS[unit]).to_integral_value(ROUND_HALF_EVEN)))
    sign = -1 if text.startswith("-") else 1
    whole, _, frac = text.lstrip("+-").partition(".")
    # isdigit() accepts '²' and other digits int() refuses; 20 digits is already past int64.
    if (whole and not (whole.isascii() and whole.isdigit())) or len(whole) > 20 \
            or (frac and not (frac.isascii() and frac.isdigit())):
        raise ValueError(text[:40])
    scale = NS[unit]
    digits = len(str(scale)) - 1
    frac_ns = int((frac + "0" * digits)[:digits]) if digits else 0
    return in_int64(sign * (int(whole or "0") * scale + frac_ns))


_ISO = re.compile(r"^(\d{4}-\d{2}-\d{2})[ T](\d{2}):(\d{2}):(\d{2})(?:\.(\d{1,9})\d*)?"
                  r"(Z|[+-]\d{2}:?\d{2})?$")


def parse_iso_ns(text: str) -> int:
    """Exact nanoseconds since the epoch from an ISO date-time (pandas writes datetime indexes
    so, e.g. rosbags-dataframe's record time); no zone means UTC. ValueError otherwise."""
    m = _ISO.match(text.strip())
    if m is None:
        raise ValueError(text[:40])
    day = _dt.date.fromisoformat(m.group(1))
    secs = (day - _EPOCH).days * 86_400 + int(m.group(2)) * 3600 + int(m.group(3)) * 60 \
        + int(m.group(4))
    zone = m.group(6)
    if zone and zone != "Z":
        sign = -1 if zone[0] == "-" else 1
        hh, mm = int(zone[1:3]), int(zone[-2:])
        secs -= sign * (hh * 3600 + mm * 60)
    return in_int64(secs * 1_000_000_000 + int(((m.group(5) or "") + "000000000")[:9]))


_EPOCH = _dt.date(1970, 1, 1)


def _converter(unit: str):  # noqa: ANN202 - str -> int
    """Integer nanosecond text takes the fast int() path; everything else parse_stamp."""
    if unit == "iso":
        return parse_iso_ns
    if unit != "ns":
        return lambda text: parse_stamp(text, unit)

    def ns(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            return parse_stamp(text, "ns")
        return in_int64(value)
    return ns


@dataclass
class _Plan:
    layout: str
    xyz_cols: tuple[int, int, int]
    stamp_cols: tuple[int, ...]  # one column, or (secs, nsecs)
    stamp_units: tuple[str | None, ...]
    stamp_source: str
    frame_col: int | None = None


def _find_position(names: list[str]) -> tuple[tuple[int, int, int], str] | None:
    for pattern, layout in _POSITION_PATTERNS:
        cols: list[int | None] = []
        for a in "xyz":
            suffix = pattern.format(a=a)
            hit = next((i for i, n in enumerate(names)
                        if re.sub(r"\s*\[.*\]$", "", n) == suffix
                        or re.sub(r"\s*\[.*\]$", "", n).endswith("." + suffix)), None)
            cols.append(hit)
        x, y, z = cols
        if x is not None and y is not None and z is not None:
            return (x, y, z), layout
    return None


def _plan(raw_names: list[str], prefer: str) -> _Plan:
    names = [normalise(n) for n in raw_names]
    found = _find_position(names)
    if found is None:
        raise ValueError("no position columns (x, y, z) among: " + ", ".join(raw_names))
    xyz, layout = found
    idx = {n: i for i, n in enumerate(names)}
    header: list[tuple[tuple[int, ...], str]] = []
    for secs, nsecs in (("header.stamp.secs", "header.stamp.nsecs"),
                        ("header.stamp.sec", "header.stamp.nanosec")):
        if secs in idx and nsecs in idx:
            header.append(((idx[secs], idx[nsecs]), f"{secs} + {nsecs}"))
    if "header.stamp" in idx:
        header.append(((idx["header.stamp"],), "header.stamp"))
    record_names = ("time", "timestamp", "timestamp [ns]", "t", "stamp", "rosbag_time",
                    "bag_time")
    record: list[tuple[tuple[int, ...], str]] = [((idx[n],), n) for n in record_names
                                                  if n in idx]
    record += [((i,), n) for i, n in enumerate(names) if n.startswith("timestamp") and
               ((i,), n) not in record]
    if names and names[0] in UNNAMED_INDEX and 0 not in xyz:
        # pandas' to_csv writes its index as an unnamed first column: rosbags-dataframe's is
        # the record time (ISO date-times), others float seconds.
        record.append(((0,), "unnamed first column (record time)"))
    if prefer == "record" and header and not record:
        raise ValueError("--record-time: this file has header stamps but no record time column")
    choices = header + record if prefer == "header" else record + header
    if not choices:
        raise ValueError("no timestamp column among: " + ", ".join(raw_names))
    cols, source = choices[0]
    units = tuple(_unit_from_name(raw_names[c]) for c in cols)
    if len(cols) == 2:
        units = ("s", "ns")
    if layout == "pose" and any(n.startswith("time") for n in names) and "header.stamp.secs" in idx:
        layout = "bagpy"
    elif layout == "pose" and "header.stamp.nanosec" in idx:
        layout = "ros2"
    elif raw_names and raw_names[0].strip().startswith("%") and layout in (
            "pose", "transform", "odometry", "kortex"):
        layout = f"rostopic-{layout}"
    if layout == "euroc" or names[0].startswith("timestamp [ns]"):
        layout = "euroc"
    frame = idx.get("header.frame_id")
    return _Plan(layout, xyz, cols, units, source, frame)


def _is_header(cells: list[str]) -> bool:
    for c in cells:
        try:
            float(c)
        except ValueError:
            return True
    return False


def _sniff(first: str) -> tuple[str | None, bool]:
    """(delimiter or None for whitespace, whether the line is a header)."""
    body = first.lstrip("#%").strip()
    counts = {d: body.count(d) for d in (",", ";", "\t")}
    best = max(counts, key=lambda d: counts[d])
    delim = best if counts[best] else None  # Excel in many locales writes ';'; TUM uses spaces
    cells = [c.strip() for c in (body.split(delim) if delim else body.split())]
    return delim, first.lstrip().startswith(("#", "%")) or _is_header(cells)


def load_poses(path: str | os.PathLike[str], stamp: str = "header",
               max_rows: int = MAX_ROWS) -> PoseTrack:
    path = os.fspath(path)
    if os.path.isdir(path):
        raise AnnotationFileError(path, "is a directory, expected a pose file")
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO would block, a device not end
            raise AnnotationFileError(path, "is not a regular file")
        fh = open(path, "rb")
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc
    with fh:
        head = fh.read(4096)
        if b"\x00" in head:
            raise AnnotationFileError(path, "binary file, not a text pose export (for a "
                                            "rosbag, export the topic with `rostopic echo -b "
                                            "BAG -p TOPIC > poses.csv`)")
        fh.seek(0)
        try:
            try:
                track = _load_fast(fh, path, stamp, max_rows)
            except ValueError:  # numbers the vectorised parser was not built for (1e-200):
                track = None  # the streaming reader below reads them, or names the bad row
            if track is not None:
                return track
            fh.seek(0)
            text = io.TextIOWrapper(fh, encoding="utf-8-sig", errors="replace", newline="")
            return _load_stream(text, path, stamp, max_rows)
        except (ValueError, csv.Error) as exc:
            raise AnnotationFileError(path, _one_line(str(exc))) from None


def _load_fast(fh: io.BufferedReader, path: str, prefer: str, max_rows: int) -> PoseTrack | None:
    """The track read column-wise with numpy (pose_columns), or None when the file is not
    plain enough (the streaming reader then reads it all, bad-row line numbers included).
    The header goes through the streaming reader's own code, so both see the same columns."""
    head = fh.read(1 << 16)
    bom = 3 if head.startswith(codecs.BOM_UTF8) else 0
    cut = head.rfind(b"\n")
    if cut < 0 or not head[bom:cut].isascii() or b"\r" in head[:cut]:
        return None
    lines = [line + "\n" for line in head[bom:cut].decode("ascii").split("\n")]
    try:
        h = _read_header(iter(lines))
        plan = _plan(h.names, prefer)
    except ValueError:
        return None  # the streaming reader gives the reason
    fh.seek(bom + sum(map(len, lines[:h.lines if h.has_header else h.lines - 1])))
    units: list[str | None] = list(plan.stamp_units)

    def converters(first_stamp: str) -> list[Callable[[str], int]]:
        if units[0] is None:  # as _read_rows: the unit from the first row's magnitude
            units[0] = "iso" if _ISO.match(first_stamp) else _unit_from_magnitude(first_stamp)
        return [_converter(u or "s") for u in units]

    try:
        got = pose_columns.read_columns(fh, ord(h.delim) if h.delim else 32, plan.stamp_cols,
                                        plan.xyz_cols, plan.frame_col, units, converters,
                                        max_rows)
    except pose_columns.Irregular:
        return None
    except pose_columns.TooMany:  # every row before was a good one: the streaming reader's
        raise ValueError(_too_many(max_rows)) from None  # error, without reading the rest
    if got is None:
        return None
    return finish(*got, plan, units, path, LoadReport())


def _too_many(max_rows: int) -> str:
    return (f"more than {max_rows:,} pose rows; split the file or thin it (e.g. keep every "
            "10th row) before loading")


def _one_line(text: str, limit: int = 300) -> str:
    """A reason quoting file content stays one printable line of sane length."""
    text = "".join(ch if ch.isprintable() else "?" for ch in text)
    return text if len(text) <= limit else text[:limit] + "..."


@dataclass
class _Header:
    delim: str | None
    names: list[str]
    has_header: bool
    first: str  # the first line that is not a comment
    lines: int  # lines read, ``first`` included


def _read_header(lines: Iterator[str]) -> _Header:
    """The column names and delimiter, from the first lines of the file."""
    line_no, first = 0, ""
    comments: list[str] = []
    for raw in lines:
        line_no += 1
        if raw.strip():
            first = raw.strip()
            if first.startswith("#") and not _looks_like_columns(first):
                comments.append(first)  # a TUM/EuRoC comment line that names no columns
                continue
            break
    if not first:
        raise ValueError("file is empty")
    delim, has_header = _sniff(first)
    if has_header:
        header_text = first.lstrip("#").strip() if first.startswith("#") else first
        names = next(csv.reader([header_text], delimiter=delim)) if delim else header_text.split()
        if first.startswith("%"):
            names[0] = "%" + names[0].lstrip("%")
    else:
        width = len(first.split(delim) if delim else first.split())
        names = (["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"][:width] if width >= 4
                 else [])
        if comments and "tx" in comments[-1]:
            names = comments[-1].lstrip("#").split()
        if len(names) < 4:
            raise ValueError(f"cannot tell the columns of a {width}-column file without a header")
    return _Header(delim, [n.strip() for n in names], has_header, first, line_no)


def _load_stream(text: io.TextIOWrapper, path: str, prefer: str, max_rows: int) -> PoseTrack:
    head = _read_header(text)
    plan = _plan(head.names, prefer)
    if head.has_header:
        return _read_rows(text, head.delim, plan, path, head.lines + 1, max_rows)
    return _read_rows(_chain([head.first + "\n"], text), head.delim, plan, path, head.lines,
                      max_rows)


def _looks_like_columns(line: str) -> bool:
    body = line.lstrip("#").strip().lower()
    return "," in body or body.startswith(("timestamp", "time", "t "))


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


def _read_rows(lines, delim: str | None, plan: _Plan, path: str, start: int,  # noqa: ANN001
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
                    units[0] = "iso" if _ISO.match(first_stamp) else \
                        _unit_from_magnitude(first_stamp)
                convert = [_converter(u or "s") for u in units]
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
            raise ValueError(_too_many(max_rows))
        stamps.append(ns)
        xs.append(x)
        ys.append(y)
        zs.append(z)
    if not stamps:
        raise ValueError(f"no usable pose rows ({report.summary()})")
    xyz = np.stack([np.frombuffer(a, dtype=np.float64) for a in (xs, ys, zs)], axis=1)
    return finish(np.frombuffer(stamps, dtype=np.int64), xyz, frame_id, plan, units, path,
                  report)


def finish(st: np.ndarray, xyz: np.ndarray, frame_id: str | None, plan: _Plan,
           units: list[str | None], path: str, report: LoadReport) -> PoseTrack:
    """Sorted, duplicate-free track from the rows in file order (both readers end here)."""
    steps = np.diff(st)
    report.unsorted = int(np.count_nonzero(steps < 0))
    if report.unsorted or not steps.all():  # strictly increasing (the usual): nothing to do
        order = np.argsort(st, kind="stable")
        st, xyz = st[order], xyz[order]
        keep = np.concatenate(([True], np.diff(st) != 0))
        report.duplicates = int(np.count_nonzero(~keep))
        st, xyz = st[keep], xyz[keep]
    report.rows = len(st)
    unit_note = "+".join(u or "?" for u in units)
    return PoseTrack(np.ascontiguousarray(st), np.ascontiguousarray(xyz), plan.layout,
                     f"{plan.stamp_source} [{unit_note}]", path, frame_id, report)
