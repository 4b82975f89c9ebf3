"""A tf tree from bag transforms, and the position of one frame in another at every stamp.

Each parent -> child edge keeps its own time series of translations and rotations (unit
quaternions, x y z w); edges from ``/tf_static`` are constant (the latest one wins, as in tf2).
The chain from the requested frame to the reference frame goes up to their common ancestor and
down again. It is evaluated at every stamp of the moving edges on that chain, only where all of
them have data (tf2 refuses to extrapolate, so do we); a moving edge sampled at another stamp is
interpolated linearly in translation and by slerp in rotation, as tf2's lookupTransform does.
The position of the frame's origin in the reference frame is the chain's translation.
"""

from __future__ import annotations

import struct
from array import array
from dataclasses import dataclass, field

import numpy as np

_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<II")
_TQ = struct.Struct("<7d")
Transform = tuple[str, str, int, tuple[float, ...]]  # parent, child, header stamp ns, tx..qw


class TfError(ValueError):
    """The tree cannot give the requested frame (a one-line reason)."""


@dataclass
class Edge:
    parent: str
    child: str
    static: bool
    stamps: np.ndarray  # int64, sorted unique
    tq: np.ndarray  # float64 (N, 7): tx ty tz qx qy qz qw


@dataclass
class _Series:
    parent: str
    child: str
    static: bool
    stamps: array = field(default_factory=lambda: array("q"))
    values: array = field(default_factory=lambda: array("d"))


def frame_name(name: str) -> str:
    """tf frame ids without the ROS 1 leading slash (``/base_link`` is ``base_link``)."""
    return name.strip().lstrip("/")


class TfCollector:
    """Streams transforms in; ``edges()`` gives the sorted per-edge series."""

    def __init__(self) -> None:
        self._series: dict[tuple[str, str, bool], _Series] = {}  # (parent, child, static)
        self._raw: dict[tuple[str, str, bool], _Series] = {}  # the same, by the ids as sent

    def add(self, parent: str, child: str, stamp: int, values: tuple[float, ...],
            static: bool) -> None:
        s = self._raw.get((parent, child, static))
        if s is None:
            key = (frame_name(parent), frame_name(child), static)
            s = self._series.get(key)
            if s is None:
                s = self._series[key] = _Series(*key)
            self._raw[(parent, child, static)] = s
        s.stamps.append(stamp)
        s.values.extend(values)

    @property
    def total(self) -> int:
        return sum(len(s.stamps) for s in self._series.values())

    def children(self) -> dict[str, tuple[int, bool]]:
        """child frame -> (transform count, static)."""
        out: dict[str, tuple[int, bool]] = {}
        for s in self._series.values():
            old = out.get(s.child)
            out[s.child] = (len(s.stamps) + (old[0] if old else 0),
                            s.static and (old[1] if old else True))
        return out

    def tree(self) -> dict[str, str]:
        """child frame -> parent frame, as the transforms name them (the first parent where a
        frame has several): what a picker shows of the tree."""
        out: dict[str, str] = {}
        for s in sorted(self._series.values(), key=lambda s: (s.child, s.parent)):
            out.setdefault(s.child, s.parent)
        return out

    def edges(self) -> dict[str, Edge]:
        """child -> edge; TfError when a frame has two parents (the tree is ambiguous)."""
        parents: dict[str, set[str]] = {}
        for s in self._series.values():
            parents.setdefault(s.child, set()).add(s.parent)
        for child, names in parents.items():
            if len(names) > 1:
                raise TfError(f"frame '{child}' has several parents ({', '.join(sorted(names))})"
                              "; a tf tree allows one")
        out: dict[str, Edge] = {}
        for s in sorted(self._series.values(), key=lambda s: s.static):  # moving edges first
            child = s.child
            stamps = np.frombuffer(s.stamps, dtype=np.int64)
            tq = np.frombuffer(s.values, dtype=np.float64).reshape(-1, 7)
            order = np.argsort(stamps, kind="stable")
            stamps, tq = stamps[order], tq[order]
            # the last sample of a stamp wins (a re-published transform replaces the old one)
            keep = np.concatenate((stamps[1:] != stamps[:-1], [True]))
            stamps, tq = stamps[keep], tq[keep].copy()
            norm = np.linalg.norm(tq[:, 3:], axis=1)
            if np.any(norm < 1e-9) or not np.all(np.isfinite(tq)):
                raise TfError(f"transform {s.parent} -> {child} has an invalid rotation or "
                              "translation")
            tq[:, 3:] /= norm[:, None]
            if s.static:
                if child in out:
                    continue  # the frame also moves (sent on /tf): the moving series wins
                stamps, tq = stamps[-1:], tq[-1:]
            out[child] = Edge(s.parent, child, s.static, stamps.copy(), tq)
        return out


def qmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product of (N, 4) x y z w quaternions."""
    ax, ay, az, aw = a[:, 0], a[:, 1], a[:, 2], a[:, 3]
    bx, by, bz, bw = b[:, 0], b[:, 1], b[:, 2], b[:, 3]
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=1)


def qrotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate (N, 3) vectors by (N, 4) unit quaternions: v + 2w(u x v) + 2u x (u x v)."""
    u, w = q[:, :3], q[:, 3:4]
    c = np.cross(u, v)
    return v + 2.0 * w * c + 2.0 * np.cross(u, c)


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a * b for (N, 7) transforms: b's frame expressed through a."""
    return np.concatenate([a[:, :3] + qrotate(a[:, 3:], b[:, :3]), qmul(a[:, 3:], b[:, 3:])],
                          axis=1)


def invert(a: np.ndarray) -> np.ndarray:
    qi = a[:, 3:] * np.array([-1.0, -1.0, -1.0, 1.0])
    return np.concatenate([-qrotate(qi, a[:, :3]), qi], axis=1)


def _slerp(q0: np.ndarray, q1: np.ndarray, w: np.ndarray) -> np.ndarray:
    dot = np.sum(q0 * q1, axis=1)
    q1 = np.where((dot < 0)[:, None], -q1, q1)
    dot = np.clip(np.abs(dot), -1.0, 1.0)
    theta = np.arccos(dot)
    small = theta < 1e-9
    sin = np.where(small, 1.0, np.sin(theta))
    a = np.where(small, 1.0 - w, np.sin((1.0 - w) * theta) / sin)
    b = np.where(small, w, np.sin(w * theta) / sin)
    q = a[:, None] * q0 + b[:, None] * q1
    q /= np.linalg.norm(q, axis=1)[:, None]
    return np.where((w == 0)[:, None], q0, q)


def sample(edge: Edge, t: np.ndarray) -> np.ndarray:
    """The edge at stamps ``t`` (inside its time span): exact at its own stamps, else blended."""
    if edge.static:
        return np.repeat(edge.tq, len(t), axis=0)
    s = edge.stamps
    right = np.clip(np.searchsorted(s, t, side="left"), 0, len(s) - 1)
    exact = s[right] == t
    left = np.clip(right - 1, 0, len(s) - 1)
    left = np.where(exact, right, left)
    span = (s[right] - s[left]).astype(np.float64)
    w = np.where(exact | (span <= 0), 0.0, (t - s[left]) / np.where(span > 0, span, 1.0))
    a, b = edge.tq[left], edge.tq[right]
    trans = a[:, :3] + (b[:, :3] - a[:, :3]) * w[:, None]
    trans = np.where((w == 0)[:, None], a[:, :3], trans)
    return np.concatenate([trans, _slerp(a[:, 3:], b[:, 3:], w)], axis=1)


def _up(edges: dict[str, Edge], frame: str) -> list[str]:
    """``frame`` and its ancestors up to the root."""
    chain = [frame]
    while chain[-1] in edges:
        parent = edges[chain[-1]].parent
        if parent in chain:
            raise TfError(f"the tf tree has a loop through '{parent}'")
        chain.append(parent)
    return chain


def all_frames(edges: dict[str, Edge]) -> set[str]:
    return set(edges) | {e.parent for e in edges.values()}


@dataclass
class Chain:
    stamps: np.ndarray
    xyz: np.ndarray
    reference: str
    path: list[str]  # frames from the child up to the common ancestor and down to the reference
    outside_window: int  # moving-edge stamps dropped because another moving edge had no data


def locate(edges: dict[str, Edge], frame: str, reference: str | None = None) -> Chain:
    """Position of ``frame``'s origin in ``reference`` (default: the tree root) over time."""
    frames = all_frames(edges)
    for name in (frame, reference):
        if name is not None and name not in frames:
            raise TfError(f"frame '{name}' is not in the tf tree (frames: "
                          f"{', '.join(sorted(frames))})")
    up_child = _up(edges, frame)
    ref = reference if reference is not None else up_child[-1]
    up_ref = _up(edges, ref)
    if up_child[-1] != up_ref[-1]:
        raise TfError(f"no transform between '{frame}' and '{ref}': they are in separate trees "
                      f"(roots '{up_child[-1]}' and '{up_ref[-1]}')")
    common = next(f for f in up_child if f in up_ref)
    down = [edges[f] for f in up_child[:up_child.index(common)]]  # child side, child first
    back = [edges[f] for f in up_ref[:up_ref.index(common)]]  # reference side
    moving = [e for e in down + back if not e.static]
    path = up_child[:up_child.index(common) + 1] + list(reversed(up_ref[:up_ref.index(common)]))
    if not moving:
        raise TfError(f"'{frame}' is linked to '{ref}' by static transforms only (its position "
                      "never changes); name a frame that moves")
    lo = max(int(e.stamps[0]) for e in moving)
    hi = min(int(e.stamps[-1]) for e in moving)
    stamps = np.unique(np.concatenate([e.stamps for e in moving]))
    inside = (stamps >= lo) & (stamps <= hi)
    dropped = int(np.count_nonzero(~inside))
    stamps = stamps[inside]
    if not len(stamps):
        raise TfError(f"the moving transforms between '{frame}' and '{ref}' never overlap in time")
    n = len(stamps)
    identity = np.tile(np.array([0.0, 0, 0, 0, 0, 0, 1]), (n, 1))
    t_child = identity
    for e in reversed(down):  # common -> ... -> child
        t_child = compose(t_child, sample(e, stamps))
    t_ref = identity
    for e in reversed(back):
        t_ref = compose(t_ref, sample(e, stamps))
    result = compose(invert(t_ref), t_child) if back else t_child
    return Chain(stamps, np.ascontiguousarray(result[:, :3]), ref, path, dropped)


def _string(raw: bytes | memoryview, at: int, cdr: bool, names: dict[bytes, str]
            ) -> tuple[str, int]:
    if cdr:
        at += -(at - 4) % 4  # CDR alignment counts from after the 4-byte encapsulation header
    (n,) = _U32.unpack_from(raw, at)
    blob = bytes(raw[at + 4:at + 4 + (n - 1 if cdr and n else n)])
    if at + 4 + n > len(raw):
        raise struct.error("string runs past the message")
    name = names.get(blob)
    if name is None:
        name = names[blob] = blob.decode("utf-8", "replace")
    return name, at + 4 + n


def decode_transforms(raw: bytes | memoryview, ros1: bool, single: bool,
                      names: dict[bytes, str]) -> list[Transform] | None:
    """The transforms of a TFMessage (or one TransformStamped) read with struct, ~10x faster
    than the generic deserialiser; None when the bytes are not the plain layout (big-endian
    CDR, or anything that does not add up), so the caller deserialises instead."""
    cdr = not ros1
    try:
        if cdr and (len(raw) < 4 or raw[1] != 1):
            return None
        at = 4 if cdr else 0
        count = 1
        if not single:
            (count,) = _U32.unpack_from(raw, at)
            at += 4
        out = []
        for _ in range(count):
            if ros1:
                at += 4  # seq
            else:
                at += -(at - 4) % 4
            sec, nsec = _STAMP.unpack_from(raw, at)
            parent, at = _string(raw, at + 8, cdr, names)
            child, at = _string(raw, at, cdr, names)
            if cdr:
                at += -(at - 4) % 8
            out.append((parent, child, sec * 1_000_000_000 + nsec, _TQ.unpack_from(raw, at)))
            at += 56
        if at != len(raw):
            return None
        return out
    except struct.error:
        return None
