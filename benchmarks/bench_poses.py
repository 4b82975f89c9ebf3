"""Pose loading and sync speed: python benchmarks/bench_poses.py [--rows N] [--values V] ...

Writes a `rostopic echo -p` PoseStamped CSV and a TUM trajectory of N rows each at 100 Hz (reused
if present), loads each R times with load_poses (pandas' C parser where installed; the median is
reported) and each once more with the streaming reader alone (which must give the same bits), times
the libraries alone on the same files (pandas, pyarrow where installed, np.loadtxt: the
``*_rows_per_s`` baselines), and syncs M image stamps at 5 Hz with jitter. ``--values realistic``
(the default) writes what real tools write: rostopic's Python repr floats (16-17 significant
digits) of a seeded random-walk position and random unit quaternions, and a TUM file as evo writes
it (numpy.savetxt's '%.18e' for every number, stamps included, no header); ``--values fixed``
writes '%.6f'-style values, the easy case of a fixed-format writer, so both figures can be quoted.
Files are read once before timing (warm page cache). Prints one JSON line with the figures and the
load averages (1 min) at start and end. Memory: ``*_peak_mb`` is the most one load had allocated at
once (tracemalloc, which numpy reports to; an untimed extra load), max_rss_mb_fast_loads the
process's peak RSS after the fast loads (the interpreter, numpy and both tracks included),
max_rss_mb the peak at the end.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import tempfile
import time
import tracemalloc
from collections.abc import Iterator

import numpy as np

from labelimg_rel.formats import poses
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.sync import sync

T0 = 1_650_000_000_000_000_000
ROSTOPIC_HEADER = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
                   "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
                   "field.pose.orientation.x,field.pose.orientation.y,"
                   "field.pose.orientation.z,field.pose.orientation.w\n")
CHUNK = 100_000  # rows written at a time: the writers' memory stays small


def trajectory(rows: int, seed: int) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """(xyz, unit quaternions xyzw) of a seeded random walk (1 cm steps from (0.5, -0.1, 0.3))
    with random orientations, CHUNK rows at a time: the digits real poses have."""
    rng = np.random.default_rng(seed)
    last = np.array([0.5, -0.1, 0.3])
    for start in range(0, rows, CHUNK):
        n = min(rows, start + CHUNK) - start
        xyz = last + np.cumsum(rng.normal(scale=0.01, size=(n, 3)), axis=0)
        q = rng.normal(size=(n, 4))
        last = xyz[-1]
        yield xyz, q / np.linalg.norm(q, axis=1, keepdims=True)


def write_csv(path: str, rows: int, values: str = "realistic") -> None:
    """A PoseStamped topic as `rostopic echo -p` writes it: integer ns stamps, Python repr
    floats (``values="fixed"``: '%.6f' positions and a constant orientation)."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(ROSTOPIC_HEADER)
        walk = trajectory(rows, seed=0)
        for start in range(0, rows, CHUNK):
            i = np.arange(start, min(rows, start + CHUNK))
            stamps = T0 + i * 10_000_000
            if values == "fixed":
                lines = [f"{s + 1_500_000},{k},{s},base_link,{0.5 + k * 1e-6:.6f},-0.1,0.3,0,0,0,"
                         "1\n" for k, s in zip(i.tolist(), stamps.tolist(), strict=True)]
            else:
                xyz, q = next(walk)
                lines = [f"{s + 1_500_000},{k},{s},map,{x!r},{y!r},{z!r},{a!r},{b!r},{c!r},"
                         f"{d!r}\n" for k, s, (x, y, z), (a, b, c, d) in
                         zip(i.tolist(), stamps.tolist(), xyz.tolist(), q.tolist(), strict=True)]
            fh.write("".join(lines))


def write_tum(path: str, rows: int, values: str = "realistic") -> None:
    """A TUM trajectory as evo writes it: ``np.savetxt(path, mat, delimiter=" ")`` ('%.18e'
    everywhere, stamps in float seconds at 100 Hz off the round seconds, no header);
    ``values="fixed"``: '%.9f' stamps and '%.6f' positions under a comment header."""
    with open(path, "w", encoding="utf-8") as fh:
        if values == "fixed":
            fh.write("# timestamp tx ty tz qx qy qz qw\n")
        walk = trajectory(rows, seed=1)
        for start in range(0, rows, CHUNK):
            i = np.arange(start, min(rows, start + CHUNK))
            if values == "fixed":
                ns = T0 + 123_456_789 + i * 10_000_000
                fh.write("".join(f"{s // 10**9}.{s % 10**9:09d} {0.5 + k * 1e-6:.6f} -0.1 0.3 0 "
                                 "0 0 1\n" for k, s in zip(i.tolist(), ns.tolist(), strict=True)))
            else:
                xyz, q = next(walk)
                stamps = T0 / 1e9 + 0.0031 + i * 0.01
                np.savetxt(fh, np.column_stack((stamps, xyz, q)), delimiter=" ")


def timed_load(path: str, streaming: bool = False, repeat: int = 1):  # noqa: ANN201
    """(track, median seconds of ``repeat`` loads)."""
    saved = poses._load_fast
    if streaming:
        poses._load_fast = lambda *a: None
    try:
        times = []
        for _ in range(repeat):
            track = None  # the last track is freed before the next load
            t = time.perf_counter()
            track = load_poses(path)
            times.append(time.perf_counter() - t)
        return track, statistics.median(times)
    finally:
        poses._load_fast = saved


def _best(fn, repeat: int) -> float:  # noqa: ANN001 - a callable of no argument
    """Median seconds of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def baselines(csv_path: str, tum_path: str, rows: int, repeat: int) -> dict[str, object]:
    """Rows/s of the libraries themselves on the same files, reading the columns we read:
    pandas' C parser (stamps as int64 for rostopic, as text for TUM, values round-trip
    exact), pyarrow's CSV reader where installed, and np.loadtxt (float stamps: not exact,
    a speed reference only). A library that is missing gives None."""
    out: dict[str, object] = {}
    try:
        import pandas as pd
    except ImportError:
        pd = None
    if pd is not None:
        out["pandas_rows_per_s"] = round(rows / _best(lambda: pd.read_csv(
            csv_path, usecols=[2, 4, 5, 6], dtype={2: "int64"}, engine="c",
            float_precision="round_trip", header=0), repeat))
        out["pandas_tum_rows_per_s"] = round(rows / _best(lambda: pd.read_csv(
            tum_path, sep=" ", header=None, usecols=[0, 1, 2, 3], dtype={0: str},
            engine="c", float_precision="round_trip", comment="#"), repeat))
    try:
        from pyarrow import csv as pa_csv
    except ImportError:
        pa_csv = None
    if pa_csv is not None:
        import pyarrow as pa

        def arrow_csv() -> None:
            pa_csv.read_csv(csv_path, convert_options=pa_csv.ConvertOptions(
                include_columns=["field.header.stamp", "field.pose.position.x",
                                 "field.pose.position.y", "field.pose.position.z"]))

        with open(tum_path, "rb") as fh:
            comment = fh.read(1) == b"#"  # the fixed files' header comment

        def arrow_tum() -> None:
            pa_csv.read_csv(tum_path, read_options=pa_csv.ReadOptions(
                autogenerate_column_names=True, skip_rows=int(comment)),
                parse_options=pa_csv.ParseOptions(delimiter=" "),
                convert_options=pa_csv.ConvertOptions(
                    include_columns=["f0", "f1", "f2", "f3"],
                    column_types={"f0": pa.string()}))

        out["pyarrow_rows_per_s"] = round(rows / _best(arrow_csv, repeat))
        out["pyarrow_tum_rows_per_s"] = round(rows / _best(arrow_tum, repeat))
    else:
        out["pyarrow_rows_per_s"] = out["pyarrow_tum_rows_per_s"] = None
    out["loadtxt_rows_per_s"] = round(rows / _best(lambda: np.loadtxt(
        csv_path, delimiter=",", skiprows=1, usecols=(2, 4, 5, 6)), 1))
    out["loadtxt_tum_rows_per_s"] = round(rows / _best(lambda: np.loadtxt(
        tum_path, usecols=(0, 1, 2, 3)), 1))
    return out


def peak_mb(path: str, streaming: bool = False) -> float:
    """The most one load had allocated at once, in MB (the track it returns included)."""
    tracemalloc.start()
    try:
        timed_load(path, streaming)
        return round(tracemalloc.get_traced_memory()[1] / 2**20, 1)
    finally:
        tracemalloc.stop()


def run(rows: int, images: int, folder: str, repeat: int = 3,
        values: str = "realistic") -> dict[str, float | str]:
    path = os.path.join(folder, f"poses_{rows}_{values}.csv")
    tum = os.path.join(folder, f"poses_{rows}_{values}.tum")
    if not os.path.exists(path):
        write_csv(path, rows, values)
    if not os.path.exists(tum):
        write_tum(tum, rows, values)
    for p in (path, tum):  # warm the page cache, 16 MB at a time (a whole-file read would be
        with open(p, "rb") as fh:  # the peak RSS reported below)
            while fh.read(1 << 24):
                pass
    load_avg = os.getloadavg()[0]
    track, load_s = timed_load(path, repeat=repeat)
    tum_track, tum_s = timed_load(tum, repeat=repeat)
    assert len(tum_track) == len(track)
    rss_fast = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    slow_track, stream_s = timed_load(path, streaming=True)
    assert np.array_equal(slow_track.stamps_ns, track.stamps_ns)
    assert np.array_equal(slow_track.xyz.view(np.int64), track.xyz.view(np.int64))
    slow_track, tum_stream_s = timed_load(tum, streaming=True)
    assert np.array_equal(slow_track.stamps_ns, tum_track.stamps_ns)
    assert np.array_equal(slow_track.xyz.view(np.int64), tum_track.xyz.view(np.int64))
    del slow_track
    peaks = {"fast_load_peak_mb": peak_mb(path), "tum_load_peak_mb": peak_mb(tum),
             "streaming_load_peak_mb": peak_mb(path, streaming=True)}
    libraries = baselines(path, tum, len(track), repeat)
    rng = np.random.default_rng(0)
    period = (int(track.stamps_ns[-1]) - T0) // images  # spread the frames over the recording
    stamps = T0 + np.arange(images, dtype=np.int64) * period + \
        rng.integers(-3_000_000, 3_000_000, images)
    t = time.perf_counter()
    res = sync(stamps, track)
    sync_s = time.perf_counter() - t
    t = time.perf_counter()
    sync(stamps, track, interpolate=True)
    interp_s = time.perf_counter() - t
    return {"rows": len(track), "values": values, "images": int(len(stamps)),
            "page_cache": "warm",
            "repeat": repeat, "load_s": round(load_s, 3),
            "load_rows_per_s": round(len(track) / load_s),
            "tum_load_s": round(tum_s, 3), "tum_rows_per_s": round(len(tum_track) / tum_s),
            "streaming_load_s": round(stream_s, 3),
            "streaming_rows_per_s": round(len(track) / stream_s),
            "tum_streaming_rows_per_s": round(len(tum_track) / tum_stream_s),
            "load_avg_1m": round(load_avg, 2), "load_avg_1m_end": round(os.getloadavg()[0], 2),
            **libraries, **peaks,
            "max_rss_mb_fast_loads": round(rss_fast, 1), "sync_ms": round(sync_s * 1e3, 2),
            "sync_interpolate_ms": round(interp_s * 1e3, 2),
            "matched": int(res.matched.sum()),
            "file_mb": round(os.path.getsize(path) / 2**20, 1),
            "tum_file_mb": round(os.path.getsize(tum) / 2**20, 1),
            "max_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--rows", type=int, default=1_000_000)
    p.add_argument("--images", type=int, default=100_000)
    p.add_argument("--repeat", type=int, default=3, help="timed loads of each file (median)")
    p.add_argument("--values", choices=["realistic", "fixed"], default="realistic",
                   help="realistic: repr floats (rostopic) and '%%.18e' (evo's TUM); "
                        "fixed: '%%.6f' values")
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    print(json.dumps(run(a.rows, a.images, a.dir, max(1, a.repeat), a.values)))


if __name__ == "__main__":
    main()
