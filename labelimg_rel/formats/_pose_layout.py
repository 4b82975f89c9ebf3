"""How a pose table is laid out: its delimiter, header, columns, stamp units, and the exact
stamp parsers. Shared by the pose table readers (formats/poses.py is the entry point), so every
reader sees the same columns and reads a stamp to the same nanosecond."""

from __future__ import annotations

import csv
import datetime as _dt
import re
from collections.abc import Iterator
from dataclasses import dataclass
from decimal import ROUND_HALF_EVEN, Decimal, InvalidOperation

from .common import INT64_MAX, INT64_MIN

NS = {"ns": 1, "us": 1_000, "ms": 1_000_000, "s": 1_000_000_000}
UNNAMED_INDEX = ("", "unnamed: 0", "index")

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


def unit_from_magnitude(text: str) -> str:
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


ISO = re.compile(r"^(\d{4}-\d{2}-\d{2})[ T](\d{2}):(\d{2}):(\d{2})(?:\.(\d{1,9})\d*)?"
                  r"(Z|[+-]\d{2}:?\d{2})?$")


def parse_iso_ns(text: str) -> int:
    """Exact nanoseconds since the epoch from an ISO date-time (pandas writes datetime indexes
    so, e.g. rosbags-dataframe's record time); no zone means UTC. ValueError otherwise."""
    m = ISO.match(text.strip())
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


def converter(unit: str):  # noqa: ANN202 - str -> int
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
class Plan:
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


def plan_columns(raw_names: list[str], prefer: str) -> Plan:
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
    return Plan(layout, xyz, cols, units, source, frame)


def _is_header(cells: list[str]) -> bool:
    for c in cells:
        try:
            float(c)
        except ValueError:
            return True
    return False


def sniff(first: str) -> tuple[str | None, bool]:
    """(delimiter or None for whitespace, whether the line is a header)."""
    body = first.lstrip("#%").strip()
    counts = {d: body.count(d) for d in (",", ";", "\t")}
    best = max(counts, key=lambda d: counts[d])
    delim = best if counts[best] else None  # Excel in many locales writes ';'; TUM uses spaces
    cells = [c.strip() for c in (body.split(delim) if delim else body.split())]
    return delim, first.lstrip().startswith(("#", "%")) or _is_header(cells)


@dataclass
class Header:
    delim: str | None
    names: list[str]
    has_header: bool
    first: str  # the first line that is not a comment
    lines: int  # lines read, ``first`` included


def read_header(lines: Iterator[str]) -> Header:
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
    delim, has_header = sniff(first)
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
    return Header(delim, [n.strip() for n in names], has_header, first, line_no)


def _looks_like_columns(line: str) -> bool:
    body = line.lstrip("#").strip().lower()
    return "," in body or body.startswith(("timestamp", "time", "t "))


