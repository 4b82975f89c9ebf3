"""A robot's positions over time, whatever file or bag they came from: the core type that sync,
the camera, the effector overlay, the export and the statistics work on. Readers (formats/poses,
formats/rosbag) build it with ``sorted_track`` so every source obeys the same rules."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

FIRST_BAD_LINES = 5


@dataclass
class LoadReport:
    """What a reader skipped, dropped or reordered, for the one-line summary users see."""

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
            where = _where(self.first_skipped_lines, self.skipped)
            rows = "bad row" if self.skipped == 1 else "bad rows"
            parts.append(f"{self.skipped} {rows} skipped" + (f" ({where})" if where else ""))
        if self.duplicates:
            parts.append(f"{self.duplicates} duplicate stamps dropped")
        if self.unsorted:
            parts.append(f"{self.unsorted} rows out of order (sorted)")
        return ", ".join(parts)


def _where(lines: list[int], skipped: int) -> str:
    """"line 3", "lines 3 and 5", or with more rows skipped than listed "first at line 3",
    "first at lines 3, 5 and 9"; "" without line numbers (a bag's messages)."""
    if not lines:
        return ""
    listed = f"line {lines[0]}" if len(lines) == 1 else \
        f"lines {', '.join(map(str, lines[:-1]))} and {lines[-1]}"
    return listed if skipped <= len(lines) else f"first at {listed}"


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


def sorted_track(st: np.ndarray, xyz: np.ndarray, layout: str, stamp_source: str, path: str,
                 frame_id: str | None, report: LoadReport) -> PoseTrack:
    """The track of rows given in file order: sorted by stamp (stable), later duplicates of a
    stamp dropped, both counted in ``report``; no copy when the rows are strictly increasing
    (the usual)."""
    steps = np.diff(st)
    report.unsorted = int(np.count_nonzero(steps < 0))
    if report.unsorted or not steps.all():
        order = np.argsort(st, kind="stable")
        st, xyz = st[order], xyz[order]
        keep = np.concatenate(([True], np.diff(st) != 0))
        report.duplicates = int(np.count_nonzero(~keep))
        st, xyz = st[keep], xyz[keep]
    report.rows = len(st)
    return PoseTrack(np.ascontiguousarray(st, dtype=np.int64),
                     np.ascontiguousarray(xyz, dtype=np.float64), layout, stamp_source, path,
                     frame_id, report)
