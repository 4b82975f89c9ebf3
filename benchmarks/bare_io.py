"""The baselines the benchmarks quote beside our own figures: what the same work costs done
bare, in the same run, so a figure reads as "x times the floor" on any machine.

``bare_replace`` is the least a durable save can do: write the bytes to a temp file beside the
target, fsync it, rename it over the target. ``median_s`` is the timing every benchmark and the
perf guard share (the median of repeats resists a burst of load from other processes).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable


def bare_replace(path: str, data: bytes, sync_dir: bool = False) -> None:
    """Write ``data`` to ``path`` with nothing else: temp file, fsync, rename; ``sync_dir``
    also fsyncs the folder (what makes the rename itself survive a power cut)."""
    tmp = f"{path}.bare.tmp"
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    try:
        os.write(fd, data)
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, path)
    if sync_dir:
        dfd = os.open(os.path.dirname(os.path.abspath(path)), os.O_RDONLY)
        try:
            os.fsync(dfd)
        finally:
            os.close(dfd)


def median_s(fn: Callable[[], object], repeat: int) -> float:
    """Median wall seconds of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(max(1, repeat)):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def load_avg() -> float:
    """The 1-minute load average (every figure is quoted with it)."""
    return round(os.getloadavg()[0], 2)
