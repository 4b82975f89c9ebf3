"""The robot poses of an open folder as one plain object: the track and how it is synced. The
pose dock edits it, the canvas overlay and saving read it, and the export receives it whole, so
the figures the user sees are the ones that get written."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .model import RobotPosition
from .pose_track import PoseTrack
from .sync import DEFAULT_TOLERANCE_MS, SyncResult, sync_images


@dataclass
class PoseSession:
    track: PoseTrack | None = None
    tolerance_ms: float = DEFAULT_TOLERANCE_MS
    offset_ms: float = 0.0
    interpolate: bool = False
    max_gap_ms: float | None = None  # None: the track's default (sync.default_max_gap_ms)
    names: list[str] = field(default_factory=list)
    result: SyncResult | None = None
    _row: dict[str, int] = field(default_factory=dict, repr=False)

    @property
    def source(self) -> str | None:
        return self.track.source if self.track is not None else None

    def set_images(self, names: list[str]) -> None:
        self.names = list(names)
        self._row = {n: i for i, n in enumerate(self.names)}
        self.resync()

    def set_track(self, track: PoseTrack | None) -> None:
        self.track = track
        self.resync()

    def resync(self) -> None:
        if self.track is None or not self.names:
            self.result = None
            return
        self.result, _known = sync_images(self.names, self.track, None, self.tolerance_ms,
                                          self.offset_ms, self.interpolate, self.max_gap_ms)

    def matched_count(self) -> int:
        return int(self.result.matched.sum()) if self.result is not None else 0

    def unmatched_names(self) -> set[str]:
        if self.result is None:
            return set()
        return {self.names[i] for i in np.flatnonzero(~self.result.matched)}

    def position_for(self, name: str) -> RobotPosition | None:
        i = self._row.get(name)
        if self.result is None or i is None or self.track is None:
            return None
        return self.result.position(i, self.track.frame_id)
