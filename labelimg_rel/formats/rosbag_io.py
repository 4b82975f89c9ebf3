"""Opening ROS bags for streaming: ROS 1 ``.bag`` files by our own chunk reader, ROS 2 sqlite3 /
mcap recordings through ``rosbags``.

Why our own ROS 1 reader: ``rosbags.rosbag1.Reader`` loads an index entry object for every message
when it opens, so memory grows with the bag and a million-message bag takes seconds before the
first message. Here a chunk is read, decompressed and dropped one at a time; the chunk's index
records give each message's offset, so fixed-layout messages can be decoded for a whole chunk at
once with numpy. ``rosbags`` still parses the message definitions and deserialises everything else.

``rosbags`` is optional: this module imports without it and ``open_bag`` then raises
AnnotationFileError naming the extra to install.
"""

from __future__ import annotations

import bz2
import os
import sqlite3
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import AnnotationFileError

NEEDS_EXTRA = "reading ROS bags needs the optional extra: pip install 'labelimg-rel[ros]'"
ROS1_MAGIC = b"#ROSBAG V2.0\n"
ROS2_SUFFIXES = (".db3", ".mcap")
ROS2_METADATA = "metadata.yaml"
BAG_KINDS = ("expected a ROS 1 .bag file, or a ROS 2 recording (its folder, its metadata.yaml, "
             "a .db3 or .mcap)")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
# One ROS 1 index entry: record time (sec, nsec) and the record's offset in the chunk.
INDEX_DTYPE = np.dtype([("sec", "<u4"), ("nsec", "<u4"), ("offset", "<u4")])


class ReadCancelled(Exception):
    """The progress callback asked to stop."""


def rosbags_modules() -> dict[str, Any]:
    """The rosbags pieces we use, imported on first need (the package is an optional extra)."""
    try:
        from rosbags.highlevel import AnyReader, AnyReaderError
        from rosbags.rosbag2 import ReaderError as Reader2Error
        from rosbags.serde import SerdeError
        from rosbags.typesys import Stores, TypesysError, get_types_from_msg, get_typestore
    except ImportError:
        return {}
    errors: tuple[type[BaseException], ...] = (AnyReaderError, Reader2Error, SerdeError,
                                               TypesysError)
    try:  # rosbags reads .db3 through apsw when it is installed: its errors are its own
        import apsw

        errors += (apsw.Error,)
    except ImportError:
        pass
    return {"AnyReader": AnyReader, "Stores": Stores, "get_typestore": get_typestore,
            "get_types_from_msg": get_types_from_msg, "errors": errors}


def read_errors(mods: dict[str, Any]) -> tuple[type[BaseException], ...]:
    """Everything a damaged bag can raise while it is read (turned into one-line errors); a
    .mcap cut to 8 bytes makes rosbags' own reader fail with TypeError."""
    return (*mods.get("errors", ()), OSError, ValueError, KeyError, IndexError, struct.error,
            sqlite3.Error, EOFError, RuntimeError, AssertionError, TypeError)


@dataclass
class Topic:
    name: str
    msgtype: str
    count: int
    conn_ids: list[int] = field(default_factory=list)
    connections: list[Any] = field(default_factory=list)  # rosbags Connection (ROS 2 only)


class Bag:
    """One open bag: its topics, a typestore for its message types and a message stream."""

    ros1: bool
    path: str
    typestore: Any
    topics: dict[str, Topic]

    def close(self) -> None:
        raise NotImplementedError

    def deserialize(self, raw: bytes | memoryview, msgtype: str) -> Any:
        raise NotImplementedError

    def messages(self, topics: list[str], start: int | None = None, stop: int | None = None
                 ) -> Iterator[tuple[str, int, bytes | memoryview]]:
        """(topic, record time ns, raw bytes) for the topics, in record time order per chunk."""
        raise NotImplementedError

    def __enter__(self) -> Bag:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def is_ros2_metadata(path: str | os.PathLike[str]) -> bool:
    """A ROS 2 recording's ``metadata.yaml``: it names the recording as well as its folder does
    (it is what a file dialog lets one pick)."""
    return os.path.basename(os.fspath(path)) == ROS2_METADATA


def open_bag(path: str | os.PathLike[str]) -> Bag:
    """The bag at ``path``; AnnotationFileError with a one-line reason when it cannot be read."""
    path = os.fspath(path)
    mods = rosbags_modules()
    if not mods:
        raise AnnotationFileError(path, NEEDS_EXTRA)
    if not os.path.exists(path):
        raise AnnotationFileError(path, "no such file or folder")
    if is_ros2_metadata(path):
        path = os.path.dirname(os.path.abspath(path))
    if os.path.isdir(path) and not os.path.isfile(os.path.join(path, ROS2_METADATA)):
        raise AnnotationFileError(path, f"a folder without {ROS2_METADATA}, so no ROS 2 "
                                        f"recording; {BAG_KINDS}")
    try:
        if os.path.isdir(path) or path.lower().endswith(ROS2_SUFFIXES):
            return _Ros2Bag(path, mods)
        with open(path, "rb") as fh:
            magic = fh.read(len(ROS1_MAGIC))
        if magic != ROS1_MAGIC:
            raise AnnotationFileError(path, f"not a ROS bag; {BAG_KINDS}")
        return _Ros1Bag(path, mods)
    except AnnotationFileError:
        raise
    except TypeError as exc:  # rosbags' mcap reader on a file cut short
        raise AnnotationFileError(path, f"cannot read the bag: truncated or damaged "
                                        f"({one_line(exc)})") from None
    except read_errors(mods) as exc:
        raise AnnotationFileError(path, f"cannot read the bag: {one_line(exc)}") from None


def one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 200 else text[:197] + "..."


class _Ros2Bag(Bag):
    def __init__(self, path: str, mods: dict[str, Any]) -> None:
        self.ros1, self.path = False, path
        default = mods["get_typestore"](mods["Stores"].ROS2_HUMBLE)
        self._reader = mods["AnyReader"]([Path(path)], default_typestore=default)
        self._reader.open()
        self.typestore = self._reader.typestore
        self.topics = {}
        for conn in self._reader.connections:
            t = self.topics.setdefault(conn.topic, Topic(conn.topic, conn.msgtype, 0))
            t.count += conn.msgcount
            t.conn_ids.append(conn.id)
            t.connections.append(conn)

    def close(self) -> None:
        if self._reader.stack is not None:
            self._reader.close()

    def deserialize(self, raw: bytes | memoryview, msgtype: str) -> Any:
        return self.typestore.deserialize_cdr(raw, msgtype)

    def messages(self, topics: list[str], start: int | None = None, stop: int | None = None
                 ) -> Iterator[tuple[str, int, bytes | memoryview]]:
        conns = [c for t in topics for c in self.topics[t].connections]
        # one recording has one reader: skip AnyReader's heap merge (a third of the time)
        source = (self._reader.readers[0].messages(connections=conns, start=start, stop=stop)
                  if len(self._reader.readers) == 1 else
                  self._reader.messages(conns, start=start, stop=stop))
        for conn, stamp, raw in source:
            yield conn.topic, stamp, raw


@dataclass
class _Chunk:
    pos: int
    start: int
    end: int
    counts: dict[int, int]


def _fields(blob: bytes | memoryview) -> dict[str, bytes]:
    """A ROS 1 record header: length-prefixed ``name=value`` fields."""
    out: dict[str, bytes] = {}
    pos, end = 0, len(blob)
    while pos < end:
        (n,) = _U32.unpack_from(blob, pos)
        if pos + 4 + n > end:
            raise ValueError("record header field runs past its record")
        item = bytes(blob[pos + 4:pos + 4 + n])
        name, sep, value = item.partition(b"=")
        if not sep:
            raise ValueError("record header field without '='")
        out[name.decode("ascii", "replace")] = value
        pos += 4 + n
    return out


def _time(value: bytes) -> int:
    sec, nsec = struct.unpack("<II", value)
    return sec * 1_000_000_000 + nsec


class _Ros1Bag(Bag):
    def __init__(self, path: str, mods: dict[str, Any]) -> None:
        self.ros1, self.path = True, path
        self._fh = open(path, "rb")
        try:
            self._open(mods)
        except BaseException:
            self._fh.close()
            raise

    def _record(self, expect: int | None = None, read_data: bool = True
                ) -> tuple[dict[str, bytes], bytes | None, int]:
        """(header fields, data or None, data length) of the record at the file position."""
        head = self._fh.read(4)
        if len(head) < 4:
            raise EOFError("unexpected end of file")
        (hl,) = _U32.unpack(head)
        blob = self._fh.read(hl + 4)
        if len(blob) < hl + 4:
            raise EOFError("unexpected end of file inside a record")
        fields = _fields(memoryview(blob)[:hl])
        (dl,) = _U32.unpack_from(blob, hl)
        op = fields.get("op", b"\xff")[0]
        if expect is not None and op != expect:
            raise ValueError(f"expected record type {expect}, found {op}")
        if not read_data:
            self._fh.seek(dl, os.SEEK_CUR)
            return fields, None, dl
        data = self._fh.read(dl)
        if len(data) < dl:
            raise EOFError("unexpected end of file inside a record")
        return fields, data, dl

    def _open(self, mods: dict[str, Any]) -> None:
        size = os.fstat(self._fh.fileno()).st_size
        self._fh.seek(len(ROS1_MAGIC))
        header, _, _ = self._record(expect=3, read_data=False)
        (index_pos,) = _U64.unpack(header["index_pos"])
        (n_conn,) = _U32.unpack(header["conn_count"])
        (n_chunk,) = _U32.unpack(header["chunk_count"])
        if index_pos == 0 or index_pos >= size:
            raise AnnotationFileError(self.path, "truncated or unindexed ROS 1 bag (the recording "
                                                 "did not finish; `rosbag reindex` can repair it)")
        self._fh.seek(index_pos)
        conns: dict[int, tuple[str, str, str]] = {}
        for _ in range(n_conn):
            fields, data, _ = self._record(expect=7)
            info = _fields(data or b"")
            conn_id = _U32.unpack(fields["conn"])[0]
            raw_type = info["type"].decode()
            pkg, _, name = raw_type.partition("/")
            msgtype = f"{pkg}/msg/{name}" if "/msg/" not in raw_type else raw_type
            conns[conn_id] = (fields["topic"].decode(), msgtype,
                              info.get("message_definition", b"").decode())
        self._chunks: list[_Chunk] = []
        for _ in range(n_chunk):
            fields, data, _ = self._record(expect=6)
            pairs = np.frombuffer(data or b"", dtype="<u4").reshape(-1, 2)
            self._chunks.append(_Chunk(_U64.unpack(fields["chunk_pos"])[0],
                                       _time(fields["start_time"]), _time(fields["end_time"]),
                                       {int(c): int(n) for c, n in pairs}))
        self._chunks.sort(key=lambda c: (c.start, c.pos))
        totals: dict[int, int] = {}
        for chunk in self._chunks:
            for c, n in chunk.counts.items():
                totals[c] = totals.get(c, 0) + n
        self.typestore = mods["get_typestore"](mods["Stores"].EMPTY)
        self._conn_topic: dict[int, str] = {}
        self.topics = {}
        for conn_id, (topic, msgtype, msgdef) in sorted(conns.items()):
            self._conn_topic[conn_id] = topic
            t = self.topics.setdefault(topic, Topic(topic, msgtype, 0))
            t.count += totals.get(conn_id, 0)
            t.conn_ids.append(conn_id)
            if msgtype not in self.typestore.fielddefs and msgdef:
                try:
                    self.typestore.register(mods["get_types_from_msg"](msgdef, msgtype))
                except mods["errors"]:
                    pass  # undecodable definition: the topic is listed but never decoded

    def close(self) -> None:
        self._fh.close()

    def deserialize(self, raw: bytes | memoryview, msgtype: str) -> Any:
        return self.typestore.deserialize_ros1(raw, msgtype)

    def chunks(self, topics: list[str], start: int | None = None, stop: int | None = None
               ) -> Iterator[tuple[bytes, dict[int, np.ndarray]]]:
        """(uncompressed chunk, {conn id: index entries}) for chunks holding the topics."""
        wanted = {c for t in topics for c in self.topics[t].conn_ids}
        for chunk in self._chunks:
            if not wanted & chunk.counts.keys():
                continue
            if (start is not None and chunk.end < start) or (stop is not None and
                                                             chunk.start >= stop):
                continue
            self._fh.seek(chunk.pos)
            fields, data, _ = self._record(expect=5)
            size = _U32.unpack(fields["size"])[0]
            compression = fields.get("compression", b"none").decode()
            data = _decompress(data or b"", compression)
            if len(data) != size:
                raise ValueError(f"chunk at byte {chunk.pos} is damaged ({len(data)} bytes, "
                                 f"expected {size})")
            entries: dict[int, np.ndarray] = {}
            for _ in range(len(chunk.counts)):
                ifields, idata, _ = self._record(expect=4)
                conn_id = _U32.unpack(ifields["conn"])[0]
                if conn_id in wanted:
                    index = np.frombuffer(idata or b"", dtype=INDEX_DTYPE)
                    if len(index) and int(index["offset"].max()) >= size:
                        raise ValueError(f"index of chunk at byte {chunk.pos} points outside it")
                    entries[conn_id] = index
            yield data, entries

    def messages(self, topics: list[str], start: int | None = None, stop: int | None = None
                 ) -> Iterator[tuple[str, int, bytes | memoryview]]:
        for data, entries in self.chunks(topics, start, stop):
            view = memoryview(data)
            rows = [(c, e) for c, e in entries.items()]
            conn_of = np.concatenate([np.full(len(e), c, dtype=np.int64) for c, e in rows])
            index = np.concatenate([e for _, e in rows])
            times = index["sec"].astype(np.int64) * 1_000_000_000 + index["nsec"]
            order = np.argsort(times, kind="stable")
            for i in order.tolist():
                t = int(times[i])
                if (start is not None and t < start) or (stop is not None and t >= stop):
                    continue
                off = int(index["offset"][i])
                (hl,) = _U32.unpack_from(view, off)
                (dl,) = _U32.unpack_from(view, off + 4 + hl)
                begin = off + 8 + hl
                if begin + dl > len(view):
                    raise ValueError("message runs past the end of its chunk")
                yield self._conn_topic[int(conn_of[i])], t, view[begin:begin + dl]


def _decompress(data: bytes, compression: str) -> bytes:
    if compression == "none":
        return data
    if compression == "bz2":
        return bz2.decompress(data)
    if compression == "lz4":
        from lz4.frame import decompress  # a dependency of rosbags

        return decompress(data)
    raise ValueError(f"unknown chunk compression {compression!r}")
