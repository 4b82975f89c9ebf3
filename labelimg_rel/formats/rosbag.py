"""Robot poses straight from ROS bags (ROS 1 ``.bag``, ROS 2 sqlite3 and mcap) with ``rosbags``.

Pose topics: PoseStamped, PoseWithCovarianceStamped, Odometry, any message with a ``header`` and
a Pose / Point inside, Kortex ``BaseCyclic_Feedback`` (when its definition is in the bag), and tf
(``TFMessage`` on ``/tf`` with ``/tf_static``, or a ``TransformStamped`` topic), where the user
names the frame and the frame it is expressed in (rosbag_tf chains them). Stamps are the header
stamps by default; a message without a header (bare Pose, Kortex feedback) uses the bag record
time and says so in ``stamp_source``.

Messages are streamed, never all held: PoseStamped-like messages are decoded a whole ROS 1 chunk
at a time with numpy (the frame_id string makes the offset vary, so the offsets are gathered per
message), or with one struct call per CDR message; everything else goes through rosbags'
deserialiser. The result is the project's PoseTrack, sorted with duplicate stamps dropped and
counted, exactly as poses.load_poses builds it.
"""

from __future__ import annotations

import os
import struct
from array import array
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import AnnotationFileError, ChoiceNeeded
from ..pose_track import LoadReport, PoseTrack, sorted_track
from .rosbag_images import ExtractReport, extract_images
from .rosbag_io import (
    Bag,
    ReadCancelled,
    open_bag,
    read_errors,
    rosbags_modules,
)
from .rosbag_io import one_line as _one_line
from .rosbag_tf import TfCollector, TfError, decode_transforms, frame_name, locate

__all__ = ["TopicInfo", "BagLoadReport", "ExtractReport", "ReadCancelled", "list_topics",
           "load_bag_poses", "extract_images"]

Progress = Callable[[int, int], bool]  # (messages done, total) -> keep going?
PROGRESS_EVERY = 20_000
TF_TYPES = ("tf2_msgs/msg/TFMessage", "tf/msg/tfMessage")
TRANSFORM_TYPE = "geometry_msgs/msg/TransformStamped"
HEADER_TYPE = "std_msgs/msg/Header"
# Types laid out as Header then a Point (Pose.position first): decoded without the deserialiser.
FAST_TYPES = ("geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/PoseWithCovarianceStamped")
_CDR = struct.Struct("<iII")
_XYZ = struct.Struct("<3d")


@dataclass
class TopicInfo:
    topic: str
    msgtype: str
    count: int
    pose_capable: bool
    kind: str = ""  # "tf", "transform", "pose" or "" (how the pose is read)
    field: str = ""  # where the position is, e.g. "pose.position" (empty for tf)
    header: bool = False  # header stamps available (else the record time is used)


@dataclass
class BagLoadReport(LoadReport):
    """LoadReport plus what is particular to bags: messages read, stamps outside the tf window."""

    messages: int = 0
    outside_window: int = 0
    notes: list[str] = field(default_factory=list)

    def summary(self) -> str:
        parts = [super().summary(), f"{self.messages} messages read"]
        if self.outside_window:
            parts.append(f"{self.outside_window} stamps outside the time span of every moving "
                         "transform dropped")
        return ", ".join(parts + self.notes)


def _fields(ts: Any, msgtype: str) -> list[tuple[str, Any]]:
    return list(ts.fielddefs[msgtype][1]) if msgtype in ts.fielddefs else []


def _find_position(ts: Any, msgtype: str, depth: int = 0) -> str | None:
    """Dotted path to the first Point ``position`` (or Kortex ``tool_pose_x``) in the message."""
    fields = _fields(ts, msgtype)
    names = {n for n, _ in fields}
    if {"tool_pose_x", "tool_pose_y", "tool_pose_z"} <= names:
        return "tool_pose_"
    nested = [(n, spec[1]) for n, spec in fields if int(spec[0]) == 2]  # Nodetype.NAME
    for n, sub in nested:
        if n == "position" and sub == "geometry_msgs/msg/Point":
            return n
    if depth < 4:
        for n, sub in nested:
            if sub in (HEADER_TYPE, "builtin_interfaces/msg/Time"):
                continue
            inner = _find_position(ts, sub, depth + 1)
            if inner is not None:
                return f"{n}.{inner}" if inner != "tool_pose_" else f"{n}.tool_pose_"
    return None


def _describe(ts: Any, topic: str, msgtype: str, count: int) -> TopicInfo:
    if msgtype in TF_TYPES:
        return TopicInfo(topic, msgtype, count, True, "tf", "", True)
    if msgtype == TRANSFORM_TYPE:
        return TopicInfo(topic, msgtype, count, True, "transform", "transform.translation", True)
    where = _find_position(ts, msgtype)
    header = any(n == "header" and spec[1] == HEADER_TYPE for n, spec in _fields(ts, msgtype))
    return TopicInfo(topic, msgtype, count, where is not None, "pose" if where else "",
                     where or "", header)


def _topic_infos(bag: Bag) -> list[TopicInfo]:
    return [_describe(bag.typestore, t.name, t.msgtype, t.count)
            for t in sorted(bag.topics.values(), key=lambda t: t.name)]


def list_topics(path: str | os.PathLike[str]) -> list[TopicInfo]:
    """Every topic with its type, message count and whether it can give robot positions."""
    with open_bag(path) as bag:
        return _topic_infos(bag)


def _is_static(topic: str) -> bool:
    return topic.rstrip("/").endswith("tf_static")


def _listing(infos: list[TopicInfo]) -> str:
    return ", ".join(f"{i.topic} ({i.msgtype.rsplit('/', 1)[-1]}, {i.count})" for i in infos)


def _pick_topic(path: str, infos: list[TopicInfo], topic: str | None, frame: str | None
                ) -> TopicInfo:
    by_name = {i.topic: i for i in infos}
    capable = [i for i in infos if i.pose_capable and not _is_static(i.topic)]
    if topic is not None:
        info = by_name.get(topic) or by_name.get("/" + topic.lstrip("/"))
        if info is None:
            raise AnnotationFileError(path, f"no topic {topic} in the bag (pose topics: "
                                            f"{_listing(capable) or 'none'})")
        if not info.pose_capable:
            raise AnnotationFileError(path, f"topic {info.topic} ({info.msgtype}) carries no pose"
                                            f" (pose topics: {_listing(capable) or 'none'})")
        return info
    if frame is not None:
        capable = [i for i in capable if i.kind in ("tf", "transform")] or capable
    if len(capable) == 1:
        return capable[0]
    if not capable:
        raise AnnotationFileError(path, "no topic carries a pose (topics: "
                                        f"{_listing(infos) or 'none'})")
    raise ChoiceNeeded(path, f"several pose topics; name one with --topic: "
                             f"{_listing(capable)}", "topic", [i.topic for i in capable])


class _Ticker:
    """Calls the progress callback every PROGRESS_EVERY messages; raises when it says stop."""

    def __init__(self, progress: Progress | None, total: int) -> None:
        self.progress, self.total, self.done, self._next = progress, total, 0, PROGRESS_EVERY

    def tick(self, n: int = 1) -> None:
        self.done += n
        if self.progress is not None and self.done >= self._next:
            self._next = self.done + PROGRESS_EVERY
            if not self.progress(min(self.done, self.total), self.total):
                raise ReadCancelled()

    def finish(self) -> None:
        if self.progress is not None and not self.progress(self.total, self.total):
            raise ReadCancelled()


def load_bag_poses(path: str | os.PathLike[str], topic: str | None = None,
                   frame: str | None = None, relative_to: str | None = None,
                   stamp: str = "header", progress: Progress | None = None) -> PoseTrack:
    """The robot positions of one bag topic as a PoseTrack (see the module docstring)."""
    path = os.fspath(path)
    if stamp not in ("header", "record"):
        raise ValueError(f"stamp must be 'header' or 'record', not {stamp!r}")
    mods = rosbags_modules()
    with open_bag(path) as bag:
        info = _pick_topic(path, _topic_infos(bag), topic, frame)
        try:
            if info.kind in ("tf", "transform"):
                return _load_tf(bag, info, frame, relative_to, stamp, progress)
            if frame is not None or relative_to is not None:
                raise AnnotationFileError(path, f"--frame and --relative-to apply to tf topics; "
                                                f"{info.topic} is a {info.msgtype}")
            return _load_pose_topic(bag, info, stamp, progress)
        except (AnnotationFileError, ReadCancelled):
            raise
        except TfError as exc:
            raise AnnotationFileError(path, str(exc)) from None
        except read_errors(mods) as exc:
            raise AnnotationFileError(path, f"cannot read {info.topic}: {_one_line(exc)}") from None


class _Columns:
    """Growing int64 stamps + float64 xyz, 32 bytes a pose; ``reserve`` preallocates for the
    chunk-at-a-time path, so a million poses are never held twice while being collected."""

    def __init__(self) -> None:
        self.stamps, self.xyz = array("q"), array("d")
        self._st: np.ndarray | None = None
        self._xyz: np.ndarray | None = None
        self._n = 0

    def add(self, stamp: int, x: float, y: float, z: float) -> None:
        self.stamps.append(stamp)
        self.xyz.extend((x, y, z))

    def reserve(self, n: int) -> None:
        self._st, self._xyz = np.empty(n, dtype=np.int64), np.empty((n, 3), dtype=np.float64)

    def add_block(self, stamps: np.ndarray, xyz: np.ndarray) -> None:
        assert self._st is not None and self._xyz is not None
        end = self._n + len(stamps)
        if end > len(self._st):  # the index undercounted: grow (rare, costs one copy)
            self._st = np.concatenate([self._st, np.empty(end, dtype=np.int64)])
            self._xyz = np.concatenate([self._xyz, np.empty((end, 3), dtype=np.float64)])
        self._st[self._n:end], self._xyz[self._n:end] = stamps, xyz
        self._n = end

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        if self._st is not None and self._xyz is not None:
            return self._st[:self._n], self._xyz[:self._n]
        return (np.frombuffer(self.stamps, dtype=np.int64),
                np.frombuffer(self.xyz, dtype=np.float64).reshape(-1, 3))


def _track(path: str, st: np.ndarray, xyz: np.ndarray, layout: str, source: str,
           frame_id: str | None, report: BagLoadReport) -> PoseTrack:
    """Finite rows, then sorted and unique: the same rules as poses.load_poses."""
    finite = np.isfinite(xyz).all(axis=1)
    if not finite.all():
        report.skipped += int(np.count_nonzero(~finite))
        st, xyz = st[finite], xyz[finite]
    del finite
    if not len(st):
        raise AnnotationFileError(path, f"no usable poses ({report.summary()})")
    return sorted_track(st, xyz, layout, source, path, frame_id, report)


def _getter(where: str) -> Callable[[Any], tuple[float, float, float]]:
    parts = where.split(".")
    leaf = parts.pop()

    def get(msg: Any) -> tuple[float, float, float]:
        obj = msg
        for p in parts:
            obj = getattr(obj, p)
        if leaf == "tool_pose_":
            return obj.tool_pose_x, obj.tool_pose_y, obj.tool_pose_z
        point = getattr(obj, leaf)
        return point.x, point.y, point.z
    return get


def _stamp_ns(header: Any) -> int:
    t = header.stamp
    return int(t.sec) * 1_000_000_000 + int(t.nanosec)


def _load_pose_topic(bag: Bag, info: TopicInfo, stamp: str, progress: Progress | None
                     ) -> PoseTrack:
    use_header = stamp == "header" and info.header
    report = BagLoadReport()
    cols = _Columns()
    ticker = _Ticker(progress, info.count)
    frame_id: str | None = None
    short = info.msgtype.rsplit("/", 1)[-1]
    if use_header and info.msgtype in FAST_TYPES and bag.ros1:
        frame_id = _fast_ros1(bag, info.topic, cols, ticker, report)
    else:
        fast_cdr = use_header and info.msgtype in FAST_TYPES
        get = _getter(info.field)
        add_stamp, add_xyz = cols.stamps.append, cols.xyz.extend
        unpack_head, unpack_xyz = _CDR.unpack_from, _XYZ.unpack_from
        for _, record_ns, raw in bag.messages([info.topic]):
            report.messages += 1
            if report.messages % PROGRESS_EVERY == 0:
                ticker.tick(PROGRESS_EVERY)
            if fast_cdr and raw[1] == 1 and len(raw) >= 16:  # little-endian CDR, fixed layout
                sec, nsec, n = unpack_head(raw, 4)
                at = ((12 + n + 7) & ~7) + 4  # the Point after the frame_id, 8-aligned
                if at + 24 <= len(raw):
                    add_stamp(sec * 1_000_000_000 + nsec)
                    add_xyz(unpack_xyz(raw, at))
                    if frame_id is None:
                        frame_id = frame_name(bytes(raw[16:15 + n]).decode("utf-8", "replace"))
                    continue
            msg = bag.deserialize(raw, info.msgtype)
            if use_header:
                ns = _stamp_ns(msg.header)
                if frame_id is None:
                    frame_id = frame_name(msg.header.frame_id)
            else:
                ns = record_ns
            cols.add(ns, *(float(v) for v in get(msg)))
    ticker.finish()
    if not use_header:
        why = "" if stamp == "record" else f" ({short} has no header)"
        report.notes.append(f"stamps are the bag record time{why}")
    source = "header.stamp [ns]" if use_header else "bag record time [ns]"
    st, xyz = cols.arrays()
    return _track(bag.path, st, xyz, f"rosbag {short}", f"{info.topic} {source}",
                  frame_id or None, report)


def _gather(buf: np.ndarray, at: np.ndarray, dtype: str) -> np.ndarray:
    size = np.dtype(dtype).itemsize
    return np.ascontiguousarray(buf[at[:, None] + np.arange(size)]).view(dtype).ravel()


def _strided(data: bytes, off: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """(stamps, xyz) without copying the chunk when its records are evenly spaced with one
    header length and one frame_id (what every recorder writes for one publisher); else None."""
    if len(off) < 2:
        return None
    stride = int(off[1] - off[0])
    if stride <= 0 or np.any(np.diff(off) != stride):
        return None
    o = int(off[0])
    (hl,) = struct.unpack_from("<I", data, o)
    body = 8 + hl
    (n,) = struct.unpack_from("<I", data, o + body + 12)
    pos = body + 16 + n
    if pos + 24 > stride or o + stride * (len(off) - 1) + pos + 24 > len(data):
        return None
    if o + stride * len(off) > len(data):
        # The last record ends the chunk short of a whole stride (topics interleave: the
        # stride spans the other topic's record too): view the rest, gather that one.
        head = _strided(data, off[:-1])
        if head is None:
            return None
        tail = _gathered(np.frombuffer(data, dtype=np.uint8), off[-1:])
        return np.concatenate([head[0], tail[0]]), np.concatenate([head[1], tail[1]])
    layout = np.dtype({"names": ["hl", "dl", "sec", "nsec", "n", "xyz"],
                       "formats": ["<u4", "<u4", "<u4", "<u4", "<u4", ("<f8", 3)],
                       "offsets": [0, 4 + hl, body + 4, body + 8, body + 12, pos],
                       "itemsize": stride})
    rec = np.ndarray(len(off), dtype=layout, buffer=data, offset=o)
    if np.any(rec["hl"] != hl) or np.any(rec["n"] != n) or np.any(rec["dl"] + body > stride):
        return None
    if np.any(rec["dl"] < pos + 24 - body):
        return None
    return rec["sec"].astype(np.int64) * 1_000_000_000 + rec["nsec"], rec["xyz"]


def _fast_ros1(bag: Any, topic: str, cols: _Columns, ticker: _Ticker, report: BagLoadReport
               ) -> str | None:
    """A ROS 1 chunk's PoseStamped messages at once: record offsets from the chunk index, then
    one strided view of the chunk (evenly spaced records), or numpy gathers of the header
    stamp, the frame_id length and the position behind it."""
    frame_id = None
    cols.reserve(bag.topics[topic].count)
    for data, entries in bag.chunks([topic]):
        buf = np.frombuffer(data, dtype=np.uint8)
        for index in entries.values():
            if not len(index):
                continue
            off = index["offset"].astype(np.int64)
            if frame_id is None:
                (h0,) = struct.unpack_from("<I", data, int(off[0]))
                b = int(off[0]) + 8 + h0
                (k,) = struct.unpack_from("<I", data, b + 12)
                frame_id = frame_name(bytes(data[b + 16:b + 16 + k]).decode("utf-8", "replace"))
            fast = _strided(data, off)
            if fast is None:
                fast = _gathered(buf, off)
            cols.add_block(*fast)
            report.messages += len(off)
            ticker.tick(len(off))
    return frame_id or None


def _gathered(buf: np.ndarray, off: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    hl = _gather(buf, off, "<u4").astype(np.int64)
    body = off + 8 + hl
    if int(body.max()) + 16 > len(buf):
        raise ValueError("a message runs past the end of its chunk")
    dl = _gather(buf, off + 4 + hl, "<u4").astype(np.int64)
    sec = _gather(buf, body + 4, "<u4").astype(np.int64)
    nsec = _gather(buf, body + 8, "<u4").astype(np.int64)
    n = _gather(buf, body + 12, "<u4").astype(np.int64)
    pos = body + 16 + n
    if np.any(pos + 24 > body + dl) or int((body + dl).max()) > len(buf):
        raise ValueError("a PoseStamped message is shorter than its layout")
    xyz = np.stack([_gather(buf, pos + 8 * k, "<f8") for k in range(3)], axis=1)
    return sec * 1_000_000_000 + nsec, xyz


def _transforms(msg: Any, single: bool) -> list[tuple[str, str, int, tuple[float, ...]]]:
    out: list[tuple[str, str, int, tuple[float, ...]]] = []
    for tr in [msg] if single else msg.transforms:
        t, q = tr.transform.translation, tr.transform.rotation
        out.append((str(tr.header.frame_id), str(tr.child_frame_id), _stamp_ns(tr.header),
                    (float(t.x), float(t.y), float(t.z), float(q.x), float(q.y), float(q.z),
                     float(q.w))))
    return out


def _load_tf(bag: Bag, info: TopicInfo, frame: str | None, relative_to: str | None,
             stamp: str, progress: Progress | None) -> PoseTrack:
    statics = [t for t in bag.topics.values()
               if _is_static(t.name) and t.msgtype in TF_TYPES + (TRANSFORM_TYPE,)
               and t.name != info.topic]
    topics = [info.topic] + [t.name for t in statics]
    types = {t: bag.topics[t].msgtype for t in topics}
    report = BagLoadReport()
    ticker = _Ticker(progress, sum(bag.topics[t].count for t in topics))
    tf = TfCollector()
    own: dict[tuple[str, bool], int] = {}  # a TransformStamped topic's own child frames
    count_own = info.kind == "transform"
    names: dict[bytes, str] = {}  # frame id bytes -> str, decoded once
    for topic, record_ns, raw in bag.messages(topics):
        report.messages += 1
        ticker.tick()
        static = _is_static(topic)
        single = types[topic] == TRANSFORM_TYPE
        decoded = decode_transforms(raw, bag.ros1, single, names)
        if decoded is None:
            decoded = _transforms(bag.deserialize(raw, types[topic]), single)
        for parent, child, header_ns, values in decoded:
            ns = header_ns if stamp == "header" else record_ns
            tf.add(parent, child, ns, values, static)
            if count_own and topic == info.topic:
                own[(frame_name(child), static)] = own.get((frame_name(child), static), 0) + 1
    ticker.finish()
    if not tf.total:
        raise TfError(f"{info.topic} holds no transforms")
    candidates = tf.children() if info.kind == "tf" else \
        {child: (n, st) for (child, st), n in own.items()}
    if frame is None:
        if len(candidates) != 1:
            listing = ", ".join(f"{c} ({n}{' static' if s else ''})" for c, (n, s) in
                                sorted(candidates.items(), key=lambda kv: (-kv[1][0], kv[0])))
            ordered = sorted(candidates, key=lambda c: (-candidates[c][0], c))
            raise ChoiceNeeded(bag.path, f"{info.topic} has {len(candidates)} child frames; "
                                         f"name one with --frame (and optionally "
                                         f"--relative-to): {listing}", "frame", ordered,
                               tf.tree())
        frame = next(iter(candidates))
    chain = locate(tf.edges(), frame_name(frame),
                   frame_name(relative_to) if relative_to is not None else None)
    report.outside_window = chain.outside_window
    report.notes.append("chain " + " -> ".join(chain.path))
    source = "header.stamp [ns]" if stamp == "header" else "bag record time [ns]"
    layout = "rosbag tf" if info.kind == "tf" else "rosbag TransformStamped"
    return _track(bag.path, chain.stamps, chain.xyz, layout,
                  f"{' + '.join(topics)} {source}; {chain.path[0]} in {chain.reference}",
                  chain.reference, report)
