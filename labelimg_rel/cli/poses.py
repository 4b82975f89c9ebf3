"""``labelimg-rel poses check``: which layout a pose file (or bag topic) has and how well it
matches the images; ``poses topics`` lists a bag's topics.

Exit 0 when every image matched, 1 when some did not, 2 on unreadable input.
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence

import numpy as np

from ..formats.image_stamps import load_image_stamps
from ..sync import default_max_gap_ms, sync_images
from .bags import cmd_poses_topics
from .common import (
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    Parser,
    add_pose_source_options,
    add_sync_options,
    check_max_gap,
    load_pose_arg,
    open_dataset,
)

# A day of tolerance already matches anything; a century of clock offset is a typo. Bounds keep
# every nanosecond figure inside int64.
MAX_TOLERANCE_MS = 86_400_000.0
MAX_OFFSET_MS = 100 * 365.25 * 86_400_000.0


def check_times(tolerance_ms: float, offset_ms: float) -> None:
    """Refuse sync times no clock could mean (one line, exit 2)."""
    if not (math.isfinite(tolerance_ms) and 0 <= tolerance_ms <= MAX_TOLERANCE_MS):
        raise CliError(f"--tolerance-ms must be a number from 0 to {MAX_TOLERANCE_MS:.0f} "
                       f"(one day), got {tolerance_ms:g}")
    if not (math.isfinite(offset_ms) and abs(offset_ms) <= MAX_OFFSET_MS):
        raise CliError(f"--offset-ms must be a number within +-{MAX_OFFSET_MS:.4g} "
                       f"(a century), got {offset_ms:g}")


def cmd_poses(argv: Sequence[str]) -> int:
    if argv and argv[0] == "topics":
        return cmd_poses_topics(argv[1:])
    p = Parser(prog="labelimg-rel poses", description="Robot pose files and ROS bags.")
    sub = p.add_subparsers(dest="action", required=True, parser_class=Parser,
                           help="what to do (labelimg-rel poses ACTION --help for each)")
    sub.add_parser("topics", help="the topics of a ROS bag, and which carry a pose",
                   add_help=False)
    c = sub.add_parser("check", help="detect the layout and sync the poses to the images",
                       description="Detect a pose file's layout (or read a bag topic) and sync "
                                   "its poses to the images by time. Exit 0 when every image "
                                   "matched, 1 when some did not, 2 on unreadable input.")
    c.add_argument("image_dir", help="folder of images named by their time stamps")
    c.add_argument("pose_file", help="pose file or ROS bag (a .bag, a ROS 2 folder, its "
                                     "metadata.yaml, a .db3 or .mcap)")
    add_pose_source_options(c)
    c.add_argument("--image-stamps", help="EuRoC data.csv, TUM rgb.txt or image,stamp CSV")
    add_sync_options(c)
    c.add_argument("--record-time", action="store_true",
                   help="use the bag record time instead of the header stamp")
    c.add_argument("--json", action="store_true", help="print the result per image as JSON")
    a = p.parse_args(argv)
    check_times(a.tolerance_ms, a.offset_ms)
    check_max_gap(a.max_gap_ms)
    names = open_dataset(a.image_dir, None).images
    track = load_pose_arg(a.pose_file, a, "pose file", a.record_time)
    stamps = load_image_stamps(a.image_stamps) if a.image_stamps else None
    res, known = sync_images(names, track, stamps, a.tolerance_ms, a.offset_ms, a.interpolate,
                             a.max_gap_ms)
    matched = int(res.matched.sum())
    if a.json:
        images = []
        for i, name in enumerate(names):
            ok = bool(res.matched[i])
            images.append({
                "image": name,
                "stamp_ns": int(res.image_stamps[i]) if known[i] else None,
                "pose_stamp_ns": int(res.pose_stamps[i]) if ok else None,
                "dt_ms": round(float(res.dt_ns[i]) / 1e6, 3) if ok else None,
                "position": [float(v) for v in res.xyz[i]] if ok else None,
            })
        print(json.dumps({"layout": track.layout, "matched": matched,
                          "unmatched": len(names) - matched, "images": images}, indent=1))
    else:
        print(f"{a.pose_file}: layout {track.layout}, stamps from {track.stamp_source}; "
              f"{track.report.summary()}")
        how = ""
        if a.interpolate:
            gap = default_max_gap_ms(track) if a.max_gap_ms is None else a.max_gap_ms
            how = f", interpolated over gaps up to {gap:.3g} ms"
        print(f"{len(names)} images: {matched} matched, {len(names) - matched} unmatched "
              f"(tolerance {a.tolerance_ms:g} ms, offset {a.offset_ms:g} ms{how})")
        if (~known).any():
            print(f"{int((~known).sum())} image(s) have no timestamp in their name or list")
        if matched:
            gaps = np.abs(res.dt_ns[res.matched]) / 1e6
            print(f"time gap |dt| ms: median {np.median(gaps):.2f}, p95 "
                  f"{np.percentile(gaps, 95):.2f}, max {gaps.max():.2f}")
        for i in np.flatnonzero(~res.matched)[:10]:
            print(f"unmatched: {names[i]}")
    return EXIT_OK if matched == len(names) else EXIT_FOUND
