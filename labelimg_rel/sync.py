"""Match each image to the robot pose nearest in time (numpy.searchsorted, all images at once).

An image whose nearest pose is further than the tolerance is *unmatched* and says so: it is never
snapped to a far pose. With ``interpolate`` (one rule for the window, every command and the
calibration) the position is the linear blend of the two poses that bracket the image time when
they are at most ``max_gap_ms`` apart; by default that is MAX_GAP_PERIODS times the track's median
pose period, so a 30 Hz topic interpolates whatever the tolerance, one or two lost messages are
bridged, and a pause in the recording is not. Elsewhere (before the first pose, after the last,
across a longer gap) the nearest pose within the tolerance is used, as without interpolation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .model import RobotPosition
from .pose_track import PoseTrack

DEFAULT_TOLERANCE_MS = 20.0
MAX_GAP_PERIODS = 3.0  # the default --max-gap-ms, in median pose periods


def default_max_gap_ms(track: PoseTrack) -> float:
    """MAX_GAP_PERIODS times the median gap between successive distinct pose stamps (0 for a
    track with fewer than two distinct stamps: nothing to interpolate between)."""
    steps = np.diff(track.stamps_ns)
    steps = steps[steps > 0]
    if not len(steps):
        return 0.0
    return MAX_GAP_PERIODS * float(np.median(steps)) / 1e6


@dataclass
class SyncResult:
    image_stamps: np.ndarray  # int64 ns, after the clock offset
    matched: np.ndarray  # bool
    pose_stamps: np.ndarray  # int64 ns of the nearest pose (valid where matched)
    dt_ns: np.ndarray  # int64 pose - image (valid where matched)
    xyz: np.ndarray  # float64 (N, 3), NaN where unmatched

    def position(self, i: int, frame: str | None = None) -> RobotPosition | None:
        if not self.matched[i]:
            return None
        x, y, z = (float(v) for v in self.xyz[i])
        return RobotPosition(x, y, z, frame=frame, stamp_ns=int(self.pose_stamps[i]),
                             dt_ms=float(self.dt_ns[i]) / 1e6)


_LIMIT = float(2**62)  # |stamp| and |gap| stay below this, so int64 arithmetic cannot wrap


def _ns(ms: float, what: str) -> int:
    if not math.isfinite(ms) or abs(ms) * 1e6 > _LIMIT:
        raise ValueError(f"{what} {ms:g} ms is out of range")
    return int(round(ms * 1e6))


def _gap(stamps: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """|stamps - t| in int64 where it cannot overflow (else int64 max), and where it can't."""
    safe = np.abs(stamps.astype(np.float64) - t.astype(np.float64)) < _LIMIT
    gap = np.abs(stamps - np.where(safe, t, stamps))
    return np.where(safe, gap, np.iinfo(np.int64).max), safe


def sync(image_stamps: np.ndarray, track: PoseTrack, tolerance_ms: float = DEFAULT_TOLERANCE_MS,
         offset_ms: float = 0.0, interpolate: bool = False,
         max_gap_ms: float | None = None) -> SyncResult:
    """ValueError for a non-finite or absurd tolerance, offset or gap. Stamps so extreme that a
    gap would overflow int64 (only corrupt ones are) come back unmatched, never wrapped.
    ``max_gap_ms`` None: default_max_gap_ms(track)."""
    raw = np.asarray(image_stamps, dtype=np.int64)
    offset = _ns(offset_ms, "clock offset")
    tol = np.int64(max(0, _ns(tolerance_ms, "tolerance")))
    # Where adding the offset or taking a gap could wrap around, compute on a safe stand-in
    # and leave the image unmatched.
    ok = np.abs(raw.astype(np.float64) + offset) < _LIMIT
    t = np.where(ok, raw, 0) + np.int64(offset) * ok
    s = track.stamps_ns
    n = len(s)
    right = np.clip(np.searchsorted(s, t), 0, n - 1)
    left = np.clip(right - 1, 0, n - 1)
    # A neighbour further away than int64 can subtract (corrupt stamps only) counts as
    # infinitely far; the differences are taken exactly where they are safe.
    d_left, safe_l = _gap(s[left], t)
    d_right, safe_r = _gap(s[right], t)
    nearest = np.where(d_left <= d_right, left, right)
    ok &= np.where(d_left <= d_right, safe_l, safe_r)
    dt = s[nearest] - np.where(ok, t, s[nearest])
    matched = (np.abs(dt) <= tol) & ok
    xyz = track.xyz[nearest].copy()
    if interpolate:
        gap = _ns(default_max_gap_ms(track) if max_gap_ms is None else max_gap_ms, "max gap")
        span = d_left.astype(np.float64) + d_right.astype(np.float64)  # no int64 wrap
        inside = (s[left] <= t) & (t <= s[right]) & (right > left) & safe_l & safe_r & \
                 (span <= max(0, gap)) & ok
        w = np.where(inside, d_left.astype(np.float64) / np.where(span > 0, span, 1.0), 0.0)
        blend = track.xyz[left] * (1 - w)[:, None] + track.xyz[right] * w[:, None]
        xyz = np.where(inside[:, None], blend, xyz)
        matched = matched | inside
    xyz[~matched] = np.nan
    return SyncResult(np.where(ok, t, raw), matched, s[nearest], dt, xyz)


def stamps_for_images(names: list[str], stamp_list: dict[str, int] | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """(stamps, known) for image names: from the list when given, else from the names."""
    from .formats.image_stamps import stamp_from_name

    stamps = np.zeros(len(names), dtype=np.int64)
    known = np.zeros(len(names), dtype=bool)
    for i, name in enumerate(names):
        value = stamp_list.get(name) if stamp_list is not None else stamp_from_name(name)
        if value is not None:
            stamps[i], known[i] = value, True
    return stamps, known


def sync_images(names: list[str], track: PoseTrack, stamp_list: dict[str, int] | None = None,
                tolerance_ms: float = DEFAULT_TOLERANCE_MS, offset_ms: float = 0.0,
                interpolate: bool = False, max_gap_ms: float | None = None
                ) -> tuple[SyncResult, np.ndarray]:
    """Sync named images; images without a known stamp come back unmatched."""
    stamps, known = stamps_for_images(names, stamp_list)
    res = sync(stamps, track, tolerance_ms, offset_ms, interpolate, max_gap_ms)
    res.matched &= known
    res.xyz[~res.matched] = np.nan
    return res, known
