"""``labelimg-rel poses topics BAG`` and ``labelimg-rel extract BAG``: ROS bags on the command line.

``poses topics`` lists every topic with its type and message count and says which can give robot
positions (and how). ``extract`` writes an image topic's frames as ``<stamp_ns>.png|.jpg``.
Exit 0 on success, 1 when ``extract`` skipped frames (each reason counted), 2 on bad arguments,
an unreadable bag or files that would be replaced without ``--overwrite``.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable, Sequence

from ..errors import AnnotationFileError
from ..formats.poses import parse_stamp
from ..formats.rosbag import ReadCancelled, list_topics
from ..formats.rosbag_images import COMPRESSED_TYPE, IMAGE_TYPE, extract_images
from .common import (
    EXIT_BAD_INPUT,
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    Parser,
    TerminalProgress,
    existing_file,
)

ABSOLUTE_S = 1_000_000_000  # --start/--end at or above this are epoch seconds, below: offsets


def _run(body: Callable[[], int]) -> int:
    """Exit codes without a traceback: one line on stderr for what cannot be read or done."""
    try:
        return body()
    except (CliError, AnnotationFileError) as exc:
        print(f"labelimg-rel: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except ReadCancelled:
        print("labelimg-rel: cancelled", file=sys.stderr)
        return EXIT_BAD_INPUT


def _how(info) -> str:  # noqa: ANN001 - a TopicInfo
    if info.kind == "tf":
        return "pose: tf (choose the frame with --frame, optionally --relative-to)"
    if info.kind == "transform":
        return "pose: transform (child frame; --relative-to chains /tf_static)"
    if info.pose_capable:
        stamps = "header stamps" if info.header else "record time (no header)"
        return f"pose: {info.field}, {stamps}"
    if info.msgtype in (IMAGE_TYPE, COMPRESSED_TYPE):
        return "images: labelimg-rel extract"
    return ""


def cmd_poses_topics(argv: Sequence[str]) -> int:
    """``poses topics BAG [--json]``: topics, types, counts and which carry a pose."""
    def body() -> int:
        p = Parser(prog="labelimg-rel poses topics",
                   description="List a bag's topics with message counts and which carry a pose.")
        p.add_argument("bag", help="ROS 1 .bag, or ROS 2 folder / .db3 / .mcap")
        p.add_argument("--json", action="store_true", help="print the topics as JSON")
        a = p.parse_args(argv)
        infos = list_topics(a.bag)
        if a.json:
            print(json.dumps([{"topic": i.topic, "msgtype": i.msgtype, "count": i.count,
                               "pose_capable": i.pose_capable, "kind": i.kind,
                               "field": i.field, "header": i.header} for i in infos], indent=1))
            return EXIT_OK
        wt = max((len(i.topic) for i in infos), default=5)
        wm = max((len(i.msgtype) for i in infos), default=4)
        wc = max((len(f"{i.count:,}") for i in infos), default=5)
        print(f"{'topic':<{wt}}  {'type':<{wm}}  {'count':>{wc}}  use")
        for i in infos:
            print(f"{i.topic:<{wt}}  {i.msgtype:<{wm}}  {i.count:>{wc},}  {_how(i)}".rstrip())
        n = sum(i.pose_capable for i in infos)
        print(f"{len(infos)} topics, {n} can give robot positions (--poses BAG --topic TOPIC)")
        return EXIT_OK
    return _run(body)


def _seconds(text: str | None, what: str) -> int | None:
    if text is None:
        return None
    try:
        ns = parse_stamp(text, "s")
    except ValueError:
        raise CliError(f"{what} {text}: expected seconds, e.g. 12.5") from None
    if ns < 0:
        raise CliError(f"{what} {text}: must not be negative")
    return ns


def cmd_extract(argv: Sequence[str]) -> int:
    """``extract BAG --topic T -o DIR``: an image topic's frames as files named by stamp."""
    def body() -> int:
        p = Parser(prog="labelimg-rel extract",
                   description="Write an image topic's frames as <header stamp ns>.png (raw "
                               "Image) or .jpg/.png (CompressedImage, bytes as recorded). "
                               "Exit 0 when every frame in range was written, 1 when some "
                               "were skipped, 2 on bad input.")
        p.add_argument("bag", help="ROS 1 .bag, or ROS 2 folder / .db3 / .mcap")
        p.add_argument("--topic", required=True, help="sensor_msgs Image or CompressedImage")
        p.add_argument("-o", "--out", required=True, help="output image folder")
        p.add_argument("--every", type=int, default=1,
                       help="keep every N-th frame (default %(default)s: all)")
        p.add_argument("--start", help="seconds: an offset from the first frame, or epoch "
                                       "seconds (>= 1e9); frames before are left out")
        p.add_argument("--end", help="seconds, as --start; frames at or after are left out")
        p.add_argument("--overwrite", action="store_true",
                       help="replace image files that already exist in the output folder")
        a = p.parse_args(argv)
        if not os.path.isdir(a.bag):  # a ROS 2 recording is a folder
            existing_file(a.bag, "bag")
        if a.every < 1:
            raise CliError("--every must be at least 1")
        start, end = _seconds(a.start, "--start"), _seconds(a.end, "--end")
        given = [v for v in (start, end) if v is not None]
        relative = bool(given) and all(v < ABSOLUTE_S * 1_000_000_000 for v in given)
        if given and not relative and any(v < ABSOLUTE_S * 1_000_000_000 for v in given):
            raise CliError("--start and --end must both be offsets or both be epoch seconds")
        if start is not None and end is not None and end <= start:
            raise CliError("--end must be after --start")
        progress = TerminalProgress(f"extract {a.topic}")
        try:
            report = extract_images(a.bag, a.topic, a.out, every=a.every, start_ns=start,
                                    end_ns=end, overwrite=a.overwrite, progress=progress,
                                    relative=relative)
        finally:
            progress.close()
        print(report.summary())
        if report.first_name is not None:
            print(f"first {report.first_name}, last {report.last_name}")
        if not report.written:
            print("no frame written", file=sys.stderr)
            return EXIT_FOUND
        return EXIT_FOUND if report.skipped or report.duplicates else EXIT_OK
    return _run(body)
