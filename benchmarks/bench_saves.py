"""What the locked, history-keeping save costs against a bare atomic write, and what fresh
lookups cost against the old cached folder listing.

python benchmarks/bench_saves.py [--files N] [--boxes B]

Writes N VOC files of B boxes (every ordered pair related) five ways, interleaved R times (the
median run is reported): the same bytes bare (``bare_io.bare_replace``: temp file, write, fsync,
rename, nothing else: the floor any durable save stands on), the same plus an fsync of the folder
(``bare_plus_dir_fsync``: what makes the rename itself durable, as our atomic write does),
``write_voc`` (serialising + our atomic write), ``Dataset.save`` with the history off (lock +
stamp check + rename) and ``Dataset.save`` with the history on (the replaced and the new version
kept). Each figure is also given as a ratio to the bare write of the same run (``*_to_bare``:
issue 27 asks a save for at most 1.2x). Then times ``quick_info`` over the folder (one stat per
candidate name).
Each way writes its own copy of the folder, loaded once before timing (the stamps a save checks,
as the window holds them). Prints one JSON line with the load average before and after.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import statistics
import sys
import tempfile
import time
from collections.abc import Callable, Iterator

from PIL import Image

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bare_io import bare_replace, load_avg

from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import to_voc_bytes, write_voc
from labelimg_rel.model import ImageAnnotation

HISTORY_ENV = "LABELIMG_REL_HISTORY_VERSIONS"


def frame(name: str, boxes: int) -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=640, height=480)
    for k in range(boxes):
        ann.add_box("red container", (5 + 6 * k, 5, 30 + 6 * k, 40))
    for s in range(1, boxes + 1):
        for o in range(1, boxes + 1):
            if s != o:
                ann.add_relation(s, "left of" if s < o else "right of", o)
    return ann


def _writers(folder: str, files: int, boxes: int) -> dict[str, Callable[[], None]]:
    """Each way of writing ``files`` frames (see the module doc), by name, each in its own
    subfolder of ``folder`` (so no writer's file is another's conflict); the folders are
    written once and loaded before anything is timed, as the window holds an open image."""
    names = [f"f{i:05d}.png" for i in range(files)]
    anns = {n: frame(n, boxes) for n in names}
    ways = ("bare_write_fsync_rename", "bare_plus_dir_fsync", "write_voc", "save_no_history",
            "save_with_history")
    dirs = {k: os.path.join(folder, k) for k in ways}
    for d in dirs.values():
        os.makedirs(d, exist_ok=True)
        for name in names:
            Image.new("RGB", (8, 8)).save(os.path.join(d, name))
            bare_replace(os.path.join(d, name[:-4] + ".xml"), to_voc_bytes(anns[name]))

    def xml(way: str, name: str) -> str:
        return os.path.join(dirs[way], name[:-4] + ".xml")

    def bare() -> None:
        for name in names:  # the bytes a save of this frame writes
            bare_replace(xml("bare_write_fsync_rename", name), to_voc_bytes(anns[name]))

    def bare_dir() -> None:
        for name in names:
            bare_replace(xml("bare_plus_dir_fsync", name), to_voc_bytes(anns[name]), True)

    def voc() -> None:
        for name in names:
            write_voc(anns[name], xml("write_voc", name))

    def saver(way: str, history: str) -> Callable[[], None]:
        with _history(history):
            dataset = Dataset(dirs[way])
            for name in names:
                dataset.load(name)  # the stamp of what is on disk, as the window holds it

        def save() -> None:
            with _history(history):
                for name in names:
                    anns[name].verified = not anns[name].verified  # a real change every time
                    dataset.save(name, anns[name])
        return save

    return {"bare_write_fsync_rename": bare, "bare_plus_dir_fsync": bare_dir, "write_voc": voc,
            "save_no_history": saver("save_no_history", "0"),
            "save_with_history": saver("save_with_history", "50")}


@contextlib.contextmanager
def _history(versions: str) -> Iterator[None]:
    saved = os.environ.get(HISTORY_ENV)
    os.environ[HISTORY_ENV] = versions
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop(HISTORY_ENV, None)
        else:
            os.environ[HISTORY_ENV] = saved


def pair(folder: str, files: int, boxes: int) -> tuple[Callable[[], None], Callable[[], None]]:
    """(the window's save with its history, a bare write of the same bytes): the perf guard's."""
    w = _writers(folder, files, boxes)
    return w["save_with_history"], w["bare_write_fsync_rename"]


def measure(folder: str, files: int, boxes: int, repeat: int = 3) -> dict[str, float]:
    """Median ms per file of each way of writing in ``folder``, interleaved ``repeat`` times,
    and the saves' ratios to the bare write of the same bytes."""
    steps = _writers(folder, files, boxes)
    times: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(max(1, repeat)):
        for key, fn in steps.items():
            t = time.perf_counter()
            fn()
            times[key].append(time.perf_counter() - t)
    out = {f"{k}_ms_per_file": round(statistics.median(v) * 1e3 / files, 3)
           for k, v in times.items()}
    floor = out["bare_write_fsync_rename_ms_per_file"]
    for k in ("bare_plus_dir_fsync", "write_voc", "save_no_history", "save_with_history"):
        out[f"{k}_to_bare"] = round(out[f"{k}_ms_per_file"] / floor, 2)
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--files", type=int, default=300)
    p.add_argument("--boxes", type=int, default=6)
    p.add_argument("--repeat", type=int, default=3, help="interleaved runs (median reported)")
    a = p.parse_args()
    out: dict[str, object] = {"files": a.files, "boxes": a.boxes, "repeat": a.repeat,
                              "relations": a.boxes * (a.boxes - 1), "loadavg_1min": load_avg()}
    with tempfile.TemporaryDirectory() as tmp:
        out.update(measure(tmp, a.files, a.boxes, a.repeat))
        dataset = Dataset(os.path.join(tmp, "save_with_history"))
        names = [f"f{i:05d}.png" for i in range(a.files)]
        start = time.perf_counter()
        infos = [dataset.quick_info(n) for n in names]
        out["quick_info_ms_per_file"] = round((time.perf_counter() - start) * 1e3 / a.files, 3)
        assert all(i.relations == a.boxes * (a.boxes - 1) for i in infos)
    out["loadavg_1min_end"] = load_avg()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
