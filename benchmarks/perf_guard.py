"""The perf regression guard's figures: each of our operations timed beside a bare baseline of
the same work in the same run, as a ratio, so a slow or loaded machine slows both sides alike.

python benchmarks/perf_guard.py            prints every ratio beside its recorded value
python benchmarks/perf_guard.py --record   measures each ratio 3 times and records the median
                                           in perf_baselines.json (do it on a quiet machine after
                                           a change that is meant to move a figure)

``tests/unit/test_perf_guard.py`` fails when a ratio is more than LIMIT (3) times its recorded
value. Figures and baselines are medians of interleaved repeats (a burst of load hits both).

- ``export``: the VG export in this process (CPU time) against a bare parse of the same files
  (lxml, json.loads, YOLO lines), on a seeded mix of 40 frames (bench_export's generator).
- ``poses_fast`` / ``poses_tum_fast``: load_poses on the fast path against the library alone
  reading the same columns (pyarrow's CSV reader where installed, else pandas' C parser), for a
  rostopic CSV and an evo TUM '%.18e' file of 20,000 rows.
- ``poses_stream``: the streaming reader against the csv module splitting the same rows and
  float() of the position cells.
- ``save``: Dataset.save with the history on against a bare write + fsync + rename of the same
  bytes (bench_saves).
- ``eval``: ``labelimg-rel eval`` in this process against json.loads of its prediction file plus
  a bare lxml parse of its label files (bench_eval's generator, 60 frames).
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import io
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
BASELINES = os.path.join(HERE, "perf_baselines.json")
LIMIT = 3.0
REPEAT = 5
POSE_ROWS = 20_000
EXPORT_FRAMES = 40

# name -> (figure, baseline): two callables timed alternately
Pair = tuple[Callable[[], object], Callable[[], object]]


def ratio(pair: Pair, repeat: int = REPEAT, cpu: bool = False) -> dict[str, float]:
    """Median seconds of the figure and of its baseline, timed alternately, and their ratio."""
    clock = time.process_time if cpu else time.perf_counter
    fig, base = [], []
    pair[0]()  # a first call outside the timing: imports, caches, page cache
    pair[1]()
    for _ in range(max(1, repeat)):
        for fn, times in ((pair[0], fig), (pair[1], base)):
            t = clock()
            fn()
            times.append(clock() - t)
            getattr(fn, "settle", lambda: None)()  # untimed: work left to a worker thread
    f, b = statistics.median(fig), statistics.median(base)
    return {"figure_s": f, "baseline_s": b, "ratio": f / b}


def export_pair(folder: str) -> Pair:
    import bench_export

    from labelimg_rel.dataset import Dataset
    from labelimg_rel.export import export_vg
    from labelimg_rel.paths import load_label_set

    images = os.path.join(folder, "export")
    bench_export.generate(images, EXPORT_FRAMES, seed=27)
    ds, labels = Dataset(images), load_label_set()
    out = os.path.join(folder, "export_out")
    return (bench_export.in_this_process(lambda: export_vg(ds, out, labels)),
            bench_export.bare_parse(bench_export.annotation_files(images)))


def _pose_files(folder: str) -> tuple[str, str]:
    import bench_poses

    csv_path = os.path.join(folder, "poses.csv")
    tum_path = os.path.join(folder, "poses.tum")
    if not os.path.exists(csv_path):
        bench_poses.write_csv(csv_path, POSE_ROWS)
        bench_poses.write_tum(tum_path, POSE_ROWS)
    return csv_path, tum_path


def _fast_load(path: str) -> Callable[[], object]:
    """load_poses of ``path`` with the fast path taken at any size (it leaves files under 16 MB
    to the streaming reader), failing if it is not taken."""
    from labelimg_rel.formats import _pose_fast, poses

    def run() -> object:
        saved_min, saved_stream = _pose_fast.MIN_BYTES, poses._load_stream
        _pose_fast.MIN_BYTES = 0

        def refuse(*_a: object) -> None:
            raise AssertionError(f"{path}: the fast path was not taken")
        poses._load_stream = refuse
        try:
            return poses.load_poses(path)
        finally:
            _pose_fast.MIN_BYTES, poses._load_stream = saved_min, saved_stream
    return run


def fast_library() -> str | None:
    """The library the fast path reads with here (None: neither is installed)."""
    from labelimg_rel.formats import _pose_arrow, _pose_pandas

    return "pyarrow" if _pose_arrow.available() else \
        "pandas" if _pose_pandas.available() else None


def pose_pairs(folder: str) -> dict[str, Pair]:
    import bench_poses

    csv_path, tum_path = _pose_files(folder)
    csv_bare, tum_bare = bench_poses.library_readers(csv_path, tum_path, fast_library())
    out: dict[str, Pair] = {}
    if csv_bare is not None and tum_bare is not None:
        out["poses_fast"] = (_fast_load(csv_path), csv_bare)
        out["poses_tum_fast"] = (_fast_load(tum_path), tum_bare)
    out["poses_stream"] = (lambda: bench_poses.timed_load(csv_path, streaming=True),
                           lambda: _csv_split(csv_path))
    return out


def _csv_split(path: str) -> None:
    with open(path, newline="", encoding="utf-8") as fh:
        rows = csv.reader(fh)
        next(rows)
        for row in rows:
            float(row[4]), float(row[5]), float(row[6])


def save_pair(folder: str) -> Pair:
    import bench_saves

    saves = os.path.join(folder, "saves")
    os.makedirs(saves, exist_ok=True)
    return bench_saves.pair(saves, files=20, boxes=6)


def eval_pair(folder: str) -> Pair:
    import bench_eval
    from lxml import etree

    from labelimg_rel.cli import main

    pred = bench_eval.build(os.path.join(folder, "eval"), 60, 20)
    images = os.path.join(folder, "eval", "images")
    xmls = [os.path.join(images, n) for n in sorted(os.listdir(images)) if n.endswith(".xml")]
    parser = etree.XMLParser(resolve_entities=False, no_network=True)

    def ours() -> None:
        with contextlib.redirect_stdout(io.StringIO()):
            code = main(["eval", images, "--predictions", pred, "--json"])
        assert code == 0

    def bare() -> None:
        with open(pred, "rb") as fh:
            json.loads(fh.read())
        for x in xmls:
            etree.parse(x, parser)
    return ours, bare


def pair_of(name: str, folder: str) -> tuple[Pair, bool] | None:
    """(figure and baseline, whether timed in CPU time) of ``name`` in ``folder``; None where
    its library is not installed."""
    if name == "export":
        return export_pair(folder), True
    if name.startswith("poses"):
        pairs = pose_pairs(folder)
        return (pairs[name], False) if name in pairs else None
    if name == "save":
        return save_pair(folder), False
    if name == "eval":
        return eval_pair(folder), True
    raise KeyError(name)


def measure(name: str, folder: str, burden: int = 0, repeat: int = REPEAT
            ) -> dict[str, float] | None:
    """The ratio ``name`` measured in ``folder`` (None: its library is not installed);
    ``burden`` extra baseline calls are added to every figure call (to show the guard fails a
    slowed figure)."""
    got = pair_of(name, folder)
    if got is None:
        return None
    (figure, baseline), cpu = got

    def burdened() -> None:
        figure()
        for _ in range(burden):
            baseline()
    return ratio((burdened if burden else figure, baseline), repeat, cpu=cpu)


def verdict(name: str, got: dict[str, float], baselines: dict[str, float]) -> str | None:
    """Why ``got`` fails the guard, or None when its ratio is within LIMIT of the record."""
    allowed = LIMIT * baselines[name]
    if got["ratio"] <= allowed:
        return None
    return (f"{name}: {got['figure_s'] * 1e3:.1f} ms is {got['ratio']:.2f}x its baseline's "
            f"{got['baseline_s'] * 1e3:.1f} ms in this run; recorded {baselines[name]:.2f}x, "
            f"allowed {allowed:.2f}x (load average {os.getloadavg()[0]:.1f})")


NAMES = ("export", "poses_fast", "poses_tum_fast", "poses_stream", "save", "eval")


def recorded() -> dict[str, float]:
    with open(BASELINES, encoding="utf-8") as fh:
        return {k: float(v) for k, v in json.load(fh)["ratios"].items()}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--record", action="store_true", help="write perf_baselines.json")
    p.add_argument("--names", default=",".join(NAMES), help="comma-separated, of: "
                   + ", ".join(NAMES))
    a = p.parse_args()
    names = [n for n in a.names.split(",") if n in NAMES]
    old = recorded() if os.path.exists(BASELINES) else {}
    new: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            runs = [measure(name, tmp) for _ in range(3 if a.record else 1)]
            got = [r["ratio"] for r in runs if r is not None]
            if not got:
                continue
            new[name] = round(statistics.median(got), 3)
            print(json.dumps({"figure": name, "ratio": new[name], "recorded": old.get(name),
                              "load_avg_1m": round(os.getloadavg()[0], 2)}), flush=True)
    if a.record:
        with open(BASELINES, "w", encoding="utf-8") as fh:
            json.dump({"note": "figure/baseline ratios recorded by `python benchmarks/"
                               "perf_guard.py --record`; the guard fails past 3x these",
                       "load_avg_1m": round(os.getloadavg()[0], 2),
                       "fast_library": fast_library(), "ratios": {**old, **new}}, fh, indent=1)
            fh.write("\n")


if __name__ == "__main__":
    main()
