"""Pose loading and sync speed, beside the libraries alone on the same files:
python benchmarks/bench_poses.py [--rows N] [--values V] [--layouts rostopic,tum,plain] ...

Writes (reused if present) N rows at 100 Hz in each layout: a `rostopic echo -p` PoseStamped CSV
(integer ns stamps, Python repr floats), a TUM trajectory as evo writes it (numpy.savetxt's
'%.18e' for every number, stamps included, no header) and a plain ``timestamp,x,y,z`` CSV (float
seconds with 9 decimals). For each layout, in rows/s (medians of R loads, warm page cache):

- ``ours``: load_poses as installed (pyarrow's CSV reader where installed, else pandas' C
  parser, else the streaming reader), checked bit for bit against the streaming reader;
- ``ours_pandas``: load_poses with the pandas backend only (what main read with before pyarrow:
  the "before" figure of the evo '%.18e' regression), ``ours_streaming``: the fallback alone;
- the libraries alone reading the same columns, stamps as text (exact, as ours keeps them):
  ``pandas_c`` (read_csv, C engine), ``pyarrow`` (pyarrow.csv.read_csv) where installed, and
  ``loadtxt`` (np.loadtxt, stamps as float64: not exact, a speed reference only).

``--values fixed`` writes '%.6f'-style values instead (the easy case of a fixed-format writer).
Then syncs M image stamps at 5 Hz with jitter to the rostopic track. Memory: ``*_peak_mb`` is the
most one load had allocated at once (tracemalloc, which numpy reports to; pyarrow's own pool is
not seen by it: ``pyarrow_pool_peak_mb`` is that pool's peak over the run), max_rss_mb the
process's peak at the end. Prints one JSON line with the load
averages (1 min) at start and end.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import resource
import statistics
import tempfile
import time
import tracemalloc
from collections.abc import Callable, Iterator

import numpy as np

from labelimg_rel.formats import _pose_fast, _pose_pandas
from labelimg_rel.formats.poses import load_poses
from labelimg_rel.pose_track import PoseTrack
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


def write_plain(path: str, rows: int, values: str = "realistic") -> None:
    """A plain ``timestamp,x,y,z`` table: float seconds with 9 decimals, repr floats
    (``values="fixed"``: '%.6f')."""
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("timestamp,x,y,z\n")
        walk = trajectory(rows, seed=2)
        for start in range(0, rows, CHUNK):
            i = np.arange(start, min(rows, start + CHUNK))
            ns = T0 + 7_654_321 + i * 10_000_000
            xyz, _q = next(walk)
            fmt = "{:.6f}" if values == "fixed" else "{!r}"
            fh.write("".join(f"{s // 10**9}.{s % 10**9:09d},{fmt.format(x)},{fmt.format(y)},"
                             f"{fmt.format(z)}\n"
                             for s, (x, y, z) in zip(ns.tolist(), xyz.tolist(), strict=True)))


# layout -> (writer, has a header row, delimiter, [stamp column, x, y, z])
LAYOUTS = {"rostopic": (write_csv, True, ",", [2, 4, 5, 6]),
           "tum": (write_tum, False, " ", [0, 1, 2, 3]),
           "plain": (write_plain, True, ",", [0, 1, 2, 3])}


@contextlib.contextmanager
def backends(names: tuple[str, ...] | None) -> Iterator[None]:
    """load_poses with only these fast backends (None: as installed; (): the streaming
    reader alone), at any file size (load_poses leaves files under 16 MB to the streaming
    reader, which is quicker than importing a library for them)."""
    saved = _pose_fast.BACKENDS, _pose_fast.MIN_BYTES
    if names is not None:
        _pose_fast.BACKENDS = names
    _pose_fast.MIN_BYTES = 0
    try:
        yield
    finally:
        _pose_fast.BACKENDS, _pose_fast.MIN_BYTES = saved


def timed_load(path: str, streaming: bool = False, repeat: int = 1,
               only: tuple[str, ...] | None = None) -> tuple[PoseTrack, float]:
    """(track, median seconds of ``repeat`` loads) with the fast backends ``only`` (None: as
    installed), or the streaming reader alone."""
    with backends(() if streaming else only):
        times = []
        track: PoseTrack | None = None
        for _ in range(max(1, repeat)):
            track = None  # the last track is freed before the next load
            t = time.perf_counter()
            track = load_poses(path)
            times.append(time.perf_counter() - t)
        assert track is not None
        return track, statistics.median(times)


def library_reader(path: str, layout: str, library: str | None) -> Callable[[], object] | None:
    """The library alone reading the columns we read (stamps as text, values as float64 that
    round correctly); None when the library is not installed."""
    _writer, header, delim, cols = LAYOUTS[layout]
    with open(path, "rb") as fh:
        header = header or fh.read(1) == b"#"  # the fixed-values TUM file's comment header
    if library == "pyarrow":
        try:
            import pyarrow as pa
            from pyarrow import csv as pa_csv
        except ImportError:
            return None
        names = [f"f{c}" for c in cols]
        opts = (pa_csv.ReadOptions(autogenerate_column_names=True, skip_rows=int(header)),
                pa_csv.ParseOptions(delimiter=delim),
                pa_csv.ConvertOptions(include_columns=names,
                                      column_types={names[0]: pa.string()}))
        return lambda: pa_csv.read_csv(path, read_options=opts[0], parse_options=opts[1],
                                       convert_options=opts[2])
    if library == "pandas":
        try:
            import pandas as pd
        except ImportError:
            return None
        extra = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 \
            else {}
        return lambda: pd.read_csv(path, sep=delim, header=None, skiprows=int(header),
                                   usecols=cols, dtype={cols[0]: str}, engine="c", **extra)
    if library == "loadtxt":
        return lambda: np.loadtxt(path, delimiter=None if delim == " " else delim,
                                  skiprows=int(header), usecols=cols)
    return None


def library_readers(csv_path: str, tum_path: str, library: str | None
                    ) -> tuple[Callable[[], object] | None, Callable[[], object] | None]:
    """The rostopic and TUM readers of ``library`` (the perf guard's baselines)."""
    return library_reader(csv_path, "rostopic", library), library_reader(tum_path, "tum", library)


def _median_s(fn: Callable[[], object], repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def same_bits(a: PoseTrack, b: PoseTrack) -> bool:
    return bool(np.array_equal(a.stamps_ns, b.stamps_ns)
                and np.array_equal(a.xyz.view(np.int64), b.xyz.view(np.int64)))


def peak_mb(path: str, streaming: bool = False) -> float:
    """The most one load had allocated at once, in MB (the track it returns included)."""
    tracemalloc.start()
    try:
        timed_load(path, streaming)
        return round(tracemalloc.get_traced_memory()[1] / 2**20, 1)
    finally:
        tracemalloc.stop()


def arrow_pool_peak_mb() -> float | None:
    """The most pyarrow's memory pool held at once in this process (tracemalloc does not see
    it); None without pyarrow."""
    try:
        import pyarrow as pa
    except ImportError:
        return None
    return round(pa.default_memory_pool().max_memory() / 2**20, 1)


def run_layout(path: str, layout: str, repeat: int) -> tuple[PoseTrack, dict[str, object]]:
    """(our track, rows/s of ours and of each library on ``path``)."""
    timed_load(path)  # untimed: the libraries' imports
    track, ours_s = timed_load(path, repeat=repeat)
    rows = len(track)
    out: dict[str, object] = {"ours": round(rows / ours_s), "ours_reads_with": used_library()}
    slow, stream_s = timed_load(path, streaming=True)
    assert same_bits(slow, track), f"{layout}: the fast path differs from the streaming reader"
    if "_pose_pandas" in _pose_fast.BACKENDS and _pose_pandas.available():
        pd_track, pd_s = timed_load(path, repeat=repeat, only=("_pose_pandas",))
        assert same_bits(pd_track, track)
        out["ours_pandas"] = round(rows / pd_s)
    out["ours_streaming"] = round(rows / stream_s)
    for library, key in (("pandas", "pandas_c"), ("pyarrow", "pyarrow"), ("loadtxt", "loadtxt")):
        reader = library_reader(path, layout, library)
        out[key] = None if reader is None else \
            round(rows / _median_s(reader, 1 if library == "loadtxt" else repeat))
    return track, out


def used_library() -> str:
    for name in _pose_fast.BACKENDS:
        module = importlib.import_module(f"labelimg_rel.formats.{name}")
        if module.available():
            return name.removeprefix("_pose_")
    return "streaming"


def run(rows: int, images: int, folder: str, repeat: int = 3, values: str = "realistic",
        layouts: tuple[str, ...] = tuple(LAYOUTS)) -> dict[str, object]:
    paths = {}
    for layout in layouts:
        path = os.path.join(folder, f"poses_{rows}_{values}.{layout}")
        if not os.path.exists(path):
            LAYOUTS[layout][0](path, rows, values)
        with open(path, "rb") as fh:  # warm the page cache, 16 MB at a time (a whole-file
            while fh.read(1 << 24):  # read would be the peak RSS reported below)
                pass
        paths[layout] = path
    load_avg = os.getloadavg()[0]
    out: dict[str, object] = {"rows": rows, "values": values, "page_cache": "warm",
                              "repeat": repeat, "unit": "rows/s",
                              "load_avg_1m": round(load_avg, 2)}
    tracks = {}
    for layout, path in paths.items():
        tracks[layout], out[layout] = run_layout(path, layout, repeat)
        out[f"{layout}_file_mb"] = round(os.path.getsize(path) / 2**20, 1)
    first = paths[layouts[0]]
    out["fast_load_peak_mb"] = peak_mb(first)
    out["pyarrow_pool_peak_mb"] = arrow_pool_peak_mb()
    out["streaming_load_peak_mb"] = peak_mb(first, streaming=True)
    track = tracks[layouts[0]]
    rng = np.random.default_rng(0)
    start = int(track.stamps_ns[0])
    period = (int(track.stamps_ns[-1]) - start) // images  # the frames over the recording
    stamps = start + np.arange(images, dtype=np.int64) * period + \
        rng.integers(-3_000_000, 3_000_000, images)
    t = time.perf_counter()
    res = sync(stamps, track)
    out["sync_ms"] = round((time.perf_counter() - t) * 1e3, 2)
    t = time.perf_counter()
    sync(stamps, track, interpolate=True)
    out["sync_interpolate_ms"] = round((time.perf_counter() - t) * 1e3, 2)
    out.update({"images": int(len(stamps)), "matched": int(res.matched.sum()),
                "load_avg_1m_end": round(os.getloadavg()[0], 2),
                "max_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                                    1)})
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--rows", type=int, default=300_000)
    p.add_argument("--images", type=int, default=100_000)
    p.add_argument("--repeat", type=int, default=3, help="timed loads of each file (median)")
    p.add_argument("--values", choices=["realistic", "fixed"], default="realistic",
                   help="realistic: repr floats (rostopic) and '%%.18e' (evo's TUM); "
                        "fixed: '%%.6f' values")
    p.add_argument("--layouts", default=",".join(LAYOUTS),
                   help="comma-separated, of: " + ", ".join(LAYOUTS))
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    layouts = tuple(x for x in a.layouts.split(",") if x)
    unknown = [x for x in layouts if x not in LAYOUTS]
    if unknown or not layouts:
        p.error(f"--layouts: unknown {', '.join(unknown) or '(none given)'}")
    os.makedirs(a.dir, exist_ok=True)
    print(json.dumps(run(a.rows, a.images, a.dir, max(1, a.repeat), a.values, layouts)))


if __name__ == "__main__":
    main()
