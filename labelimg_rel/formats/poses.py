"""Robot pose tables: every layout users have, recognised from the header, never asked for.

Layouts: ``rostopic echo -p`` CSV (PoseStamped, TransformStamped, Odometry, Kortex base feedback),
bagpy CSV, rosbags / ROS 2 CSV (``sec``/``nanosec``), TUM trajectories, EuRoC ground truth and plain
``timestamp,x,y,z``. Stamps become int64 nanoseconds parsed from the text (a float64 cannot hold
19 digits). The unit comes from the column name first and the magnitude second. The header stamp
is preferred over the bag record time; ``stamp="record"`` picks the other.

``load_poses`` is the one entry point. A large plain file is read by a library's CSV parser
(_pose_fast: pyarrow's where installed, else pandas' C parser), any other file by the streaming
reader (_pose_stream), which reads any file in bounded memory and skips and counts bad rows; all
give the same track to the bit.
The layout rules they share are in _pose_layout. ``PoseTrack`` is a core type (pose_track.py),
named here too for older imports.
"""

from __future__ import annotations

import csv
import io
import os
import stat

from ..errors import AnnotationFileError
from ..pose_track import FIRST_BAD_LINES, LoadReport, PoseTrack
from ._pose_fast import load_fast as _load_fast
from ._pose_layout import NS, normalise, parse_iso_ns, parse_stamp
from ._pose_stream import load_stream as _load_stream
from .common import INT64_MAX, INT64_MIN

__all__ = ["FIRST_BAD_LINES", "INT64_MAX", "INT64_MIN", "MAX_ROWS", "NS", "LoadReport",
           "PoseTrack", "load_poses", "normalise", "parse_iso_ns", "parse_stamp"]

# 32 bytes a row in memory: 50 M rows (a 4 GB rostopic export, ~14 h at 1 kHz) is 1.6 GB.
MAX_ROWS = 50_000_000


def load_poses(path: str | os.PathLike[str], stamp: str = "header",
               max_rows: int = MAX_ROWS) -> PoseTrack:
    """The sorted, duplicate-free track of a pose table; AnnotationFileError with a one-line
    reason naming the file for anything that is not one."""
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
            except ValueError:  # anything the fast reader did not expect: the streaming
                track = None  # reader below reads the file, or names the bad row
            if track is not None:
                return track
            fh.seek(0)
            text = io.TextIOWrapper(fh, encoding="utf-8-sig", errors="replace", newline="")
            return _load_stream(text, path, stamp, max_rows)
        except (ValueError, csv.Error) as exc:
            raise AnnotationFileError(path, _one_line(str(exc))) from None


def _one_line(text: str, limit: int = 300) -> str:
    """A reason quoting file content stays one printable line of sane length."""
    text = "".join(ch if ch.isprintable() else "?" for ch in text)
    return text if len(text) <= limit else text[:limit] + "..."


