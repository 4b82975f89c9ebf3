"""Camera frames from a bag image topic into a folder named by header stamp, ready to label.

``sensor_msgs/Image`` frames (rgb8, bgr8, rgba8, bgra8, mono8, and 16-bit mono / depth kept as
16-bit grayscale PNG with a note) are written as PNG through Pillow; ``CompressedImage`` JPEG and
PNG frames are written byte for byte as recorded, never re-encoded. Names are
``<header stamp ns>.jpg|.png``, which the pose sync reads back as the image time.

Files are written by a few threads (atomic_write_bytes fsyncs each one, which alone would cap the
rate near 150 frames/s on ext4), with at most a few frames in flight so memory stays flat.

The bag is read twice: a cheap first pass reads only the header stamps (at the same offsets in
ROS 1 and CDR messages) so that every target name is known, and refused when it exists, before
anything is written; the second pass writes each file atomically.
"""

from __future__ import annotations

import io
import os
import struct
from collections import deque
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from ..atomic import atomic_write_bytes, make_dirs
from ..errors import AnnotationFileError, RefusedError
from .rosbag_io import Bag, ReadCancelled, one_line, open_bag, read_errors, rosbags_modules

Progress = Callable[[int, int], bool]
IMAGE_TYPE = "sensor_msgs/msg/Image"
COMPRESSED_TYPE = "sensor_msgs/msg/CompressedImage"
_STAMP = struct.Struct("<II")  # header stamp sec, nsec: bytes 4..12 in ROS 1 and in CDR
_EXTS = (".jpg", ".jpeg", ".png")
# encoding -> (Pillow mode, channels, bytes per channel, swap BGR to RGB)
_RAW = {
    "rgb8": ("RGB", 3, 1, False), "bgr8": ("RGB", 3, 1, True),
    "rgba8": ("RGBA", 4, 1, False), "bgra8": ("RGBA", 4, 1, True),
    "mono8": ("L", 1, 1, False), "8uc1": ("L", 1, 1, False),
    "mono16": ("I;16", 1, 2, False), "16uc1": ("I;16", 1, 2, False),
}
PROGRESS_EVERY = 50
WRITERS = 8  # each atomic write waits on two fsyncs; in parallel the disk batches them (~13x)


@dataclass
class ExtractReport:
    out_dir: str
    topic: str
    written: int = 0
    frames: int = 0  # messages on the topic
    outside_window: int = 0
    thinned: int = 0  # left out by --every
    duplicates: int = 0  # a second frame with a stamp already written
    skipped: dict[str, int] = field(default_factory=dict)  # reason -> count
    notes: list[str] = field(default_factory=list)
    first_name: str | None = None
    last_name: str | None = None

    def skip(self, reason: str) -> None:
        self.skipped[reason] = self.skipped.get(reason, 0) + 1

    def summary(self) -> str:
        parts = [f"wrote {self.written} of {self.frames} frames from {self.topic} to "
                 f"{self.out_dir}"]
        if self.outside_window:
            parts.append(f"{self.outside_window} outside --start/--end")
        if self.thinned:
            parts.append(f"{self.thinned} left out by --every")
        if self.duplicates:
            parts.append(f"{self.duplicates} with a stamp already written skipped")
        parts += [f"{n} skipped: {why}" for why, n in sorted(self.skipped.items())]
        return ", ".join(parts + self.notes)


def _header_stamp(raw: bytes | memoryview) -> int:
    sec, nsec = _STAMP.unpack_from(raw, 4)
    return sec * 1_000_000_000 + nsec


def _selected(bag: Bag, topic: str, every: int, start_ns: int | None, end_ns: int | None,
              relative: bool, report: ExtractReport, progress: Progress | None
              ) -> Iterator[tuple[int, bytes | memoryview]]:
    """(stamp, raw message) of the frames to write, in record order."""
    first: int | None = None
    kept = 0
    total = bag.topics[topic].count
    for i, (_, _, raw) in enumerate(bag.messages([topic])):
        report.frames += 1
        if progress is not None and i % PROGRESS_EVERY == 0 and not progress(i, total):
            raise ReadCancelled()
        ns = _header_stamp(raw)
        if first is None:
            first = ns
        lo = start_ns + (first if relative else 0) if start_ns is not None else None
        hi = end_ns + (first if relative else 0) if end_ns is not None else None
        if (lo is not None and ns < lo) or (hi is not None and ns >= hi):
            report.outside_window += 1
            continue
        kept += 1
        if (kept - 1) % every:
            report.thinned += 1
            continue
        yield ns, raw


def _raw_png(msg: object, report: ExtractReport) -> bytes | None:
    from PIL import Image

    enc = str(msg.encoding).lower()  # type: ignore[attr-defined]
    spec = _RAW.get(enc)
    if spec is None:
        report.skip(f"encoding {msg.encoding!r} not supported")  # type: ignore[attr-defined]
        return None
    mode, ch, size, swap = spec
    h, w, step = int(msg.height), int(msg.width), int(msg.step)  # type: ignore[attr-defined]
    data = np.asarray(msg.data, dtype=np.uint8)  # type: ignore[attr-defined]
    row = w * ch * size
    if h <= 0 or w <= 0 or step < row or len(data) < step * h:
        report.skip("image data shorter than its size")
        return None
    px = data[:step * h].reshape(h, step)[:, :row]
    if size == 2:
        order = ">" if msg.is_bigendian else "<"  # type: ignore[attr-defined]
        px = np.ascontiguousarray(px).view(f"{order}u2").astype("<u2").reshape(h, w)
        if "16-bit frames written as 16-bit grayscale PNG (values kept)" not in report.notes:
            report.notes.append("16-bit frames written as 16-bit grayscale PNG (values kept)")
        image = Image.frombytes("I;16", (w, h), px.tobytes())
    else:
        px = px.reshape(h, w, ch) if ch > 1 else px.reshape(h, w)
        if swap:
            px = px[:, :, [2, 1, 0, 3][:ch]]
        image = Image.frombytes(mode, (w, h), np.ascontiguousarray(px).tobytes())
    out = io.BytesIO()
    image.save(out, format="PNG", compress_level=1)
    return out.getvalue()


def _compressed(msg: object, report: ExtractReport) -> tuple[bytes, str] | None:
    data = bytes(np.asarray(msg.data, dtype=np.uint8))  # type: ignore[attr-defined]
    fmt = str(msg.format)  # type: ignore[attr-defined]
    if "compresseddepth" in fmt.lower():
        report.skip(f"compressedDepth frames ({fmt!r}) are depth maps, not images")
        return None
    if data[:3] == b"\xff\xd8\xff":
        return data, ".jpg"
    if data[:8] == b"\x89PNG\r\n\x1a\n":
        return data, ".png"
    report.skip(f"compressed format {fmt!r} is neither JPEG nor PNG")
    return None


def extract_images(path: str | os.PathLike[str], topic: str, out_dir: str | os.PathLike[str],
                   every: int = 1, start_ns: int | None = None, end_ns: int | None = None,
                   overwrite: bool = False, progress: Progress | None = None,
                   relative: bool = False) -> ExtractReport:
    """Write the topic's frames as ``<stamp_ns>.png|.jpg``; start/end bound the header stamp
    (end exclusive), as offsets from the first frame's stamp when ``relative``."""
    path, out_dir = os.fspath(path), os.fspath(out_dir)
    if every < 1:
        raise ValueError("every must be at least 1")
    mods = rosbags_modules()
    with open_bag(path) as bag:
        t = bag.topics.get(topic) or bag.topics.get("/" + topic.lstrip("/"))
        images = [f"{x.name} ({x.msgtype.rsplit('/', 1)[-1]}, {x.count})"
                  for x in bag.topics.values() if x.msgtype in (IMAGE_TYPE, COMPRESSED_TYPE)]
        if t is None or t.msgtype not in (IMAGE_TYPE, COMPRESSED_TYPE):
            what = "no topic" if t is None else f"topic {t.name} ({t.msgtype}) is not an image"
            raise AnnotationFileError(path, f"{what} {topic if t is None else ''}".strip() +
                                      f" (image topics: {', '.join(images) or 'none'})")
        if os.path.exists(out_dir) and not os.path.isdir(out_dir):
            raise AnnotationFileError(out_dir, "is a file, expected a folder")
        try:
            return _extract(bag, t.name, t.msgtype, out_dir, every, start_ns, end_ns, overwrite,
                            progress, relative)
        except (AnnotationFileError, ReadCancelled):
            raise
        except read_errors(mods) as exc:
            raise AnnotationFileError(path, f"cannot read {t.name}: {one_line(exc)}; no frame "
                                            "written (a truncated recording: copy it again)"
                                      ) from None


def _extract(bag: Bag, topic: str, msgtype: str, out_dir: str, every: int,
             start_ns: int | None, end_ns: int | None, overwrite: bool,
             progress: Progress | None, relative: bool) -> ExtractReport:
    scan = ExtractReport(out_dir, topic)
    if not overwrite and os.path.isdir(out_dir):
        with os.scandir(out_dir) as it:
            present = {e.name for e in it}
        for ns, _ in _selected(bag, topic, every, start_ns, end_ns, relative, scan, None):
            hits = [f"{ns}{ext}" for ext in _EXTS if f"{ns}{ext}" in present]
            if hits:
                raise RefusedError(os.path.join(out_dir, hits[0]),
                                   "image file(s) already exist; not replaced (use --overwrite "
                                   "to replace them)")
    report = ExtractReport(out_dir, topic)
    new_dir = not os.path.isdir(out_dir)
    make_dirs(out_dir)
    before = set() if new_dir else set(os.listdir(out_dir))
    try:
        with _Writers() as writers:
            _write_all(bag, topic, msgtype, out_dir, every, start_ns, end_ns, progress,
                       relative, report, writers)
    except BaseException:  # a bag damaged half-way, a full disk: a re-run must not be refused
        _remove_new_frames(out_dir, before, new_dir)
        raise
    finally:
        if new_dir and not report.written:
            _remove_if_empty(out_dir)  # no frame written: leave no empty folder behind
    if progress is not None and not progress(report.frames, report.frames):
        raise ReadCancelled()
    return report


def _remove_new_frames(out_dir: str, before: set[str], new_dir: bool) -> None:
    """Remove the frames this run wrote (``<stamp>.png|.jpg`` not there before), and the folder
    when this run made it: a failed extract leaves the folder as it found it."""
    try:
        names = set(os.listdir(out_dir)) - before
    except OSError:
        return
    for name in names:
        stem, ext = os.path.splitext(name)
        if stem.isdigit() and ext in _EXTS:
            try:
                os.unlink(os.path.join(out_dir, name))
            except OSError:
                pass
    if new_dir:
        try:
            os.rmdir(out_dir)
        except OSError:
            pass


def _remove_if_empty(folder: str) -> None:
    try:
        os.rmdir(folder)  # refuses a folder that holds anything
    except OSError:
        pass


class _Writers:
    """atomic_write_bytes on a small thread pool; the first error is raised in the caller."""

    def __init__(self) -> None:
        self._pool = ThreadPoolExecutor(WRITERS, thread_name_prefix="extract")
        self._pending: deque[Future[int]] = deque()

    def write(self, path: str, data: bytes) -> None:
        while len(self._pending) >= 2 * WRITERS:
            self._pending.popleft().result()
        self._pending.append(self._pool.submit(atomic_write_bytes, path, data))

    def __enter__(self) -> _Writers:
        return self

    def __exit__(self, *exc: object) -> None:
        try:
            while self._pending:
                self._pending.popleft().result()
        finally:
            for f in self._pending:
                f.cancel()
            self._pool.shutdown(wait=True)


def _write_all(bag: Bag, topic: str, msgtype: str, out_dir: str, every: int,
               start_ns: int | None, end_ns: int | None, progress: Progress | None,
               relative: bool, report: ExtractReport, writers: _Writers) -> None:
    done: set[int] = set()
    for ns, raw in _selected(bag, topic, every, start_ns, end_ns, relative, report, progress):
        if ns in done:
            report.duplicates += 1
            continue
        msg = bag.deserialize(raw, msgtype)
        if msgtype == IMAGE_TYPE:
            png = _raw_png(msg, report)
            out = (png, ".png") if png is not None else None
        else:
            out = _compressed(msg, report)
        if out is None:
            continue
        name = f"{ns}{out[1]}"
        target = os.path.join(out_dir, name)
        if not done:
            atomic_write_bytes(target, out[0])  # the first alone: it sweeps stale temp files
        else:
            writers.write(target, out[0])
        done.add(ns)
        report.written += 1
        if report.first_name is None:
            report.first_name = name
        report.last_name = name
