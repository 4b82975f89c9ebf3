"""What the locked, history-keeping save costs against a bare atomic write, and what fresh
lookups cost against the old cached folder listing.

python benchmarks/bench_saves.py [--files N] [--boxes B] [--repeat R]

Writes N VOC files of B boxes (every ordered pair related) five ways, taking turns file by file,
R rounds (the median per file is reported; a burst of other processes' disk writes meets every
way alike):

- ``bare_write_fsync_rename``: the same bytes bare (``bare_io.bare_replace``: temp file, write,
  fsync, rename, nothing else: the floor any durable save stands on);
- ``bare_plus_dir_fsync``: the same plus an fsync of the folder (what makes the rename itself
  survive a power cut);
- ``write_voc``: serialising + our atomic write (folder fsync included);
- ``save_no_history``: ``Dataset.save`` with the history off (lock + stamp check + rename; the
  folder fsync follows on a worker thread, after the save returned);
- ``save_with_history``: the same with the history on (the replaced version kept and fsynced
  before the rename when the history lacks it, the new one kept and fsynced on the worker).

Each figure is also given as a ratio to the bare write of the same run (``*_to_bare``: issue 27
asks a save for at most 1.2x), and the save with history against the bare write plus its folder
fsync. A save's figure is the time until it returns (what the annotator waits for);
``*_with_worker_ms_per_file`` adds the worker's fsyncs, which finish before the next way
writes (so they slow no other figure). Then times ``quick_info`` over the folder (one stat per
candidate name). Each way writes its own copy of the folder, loaded once before timing (the
stamps a save checks, as the window holds them). Prints one JSON line with the load average
before and after.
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

from labelimg_rel import history_sync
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


WAYS = ("bare_write_fsync_rename", "bare_plus_dir_fsync", "write_voc", "save_no_history",
        "save_with_history")


def _writers(folder: str, files: int, boxes: int) -> dict[str, Callable[[int], None]]:
    """Each way of writing frame ``i`` of ``files`` (see the module doc), by name, each in its
    own subfolder of ``folder`` (so no writer's file is another's conflict); the folders are
    written once and loaded before anything is timed, as the window holds an open image."""
    names = [f"f{i:05d}.png" for i in range(files)]
    anns = {n: frame(n, boxes) for n in names}
    dirs = {k: os.path.join(folder, k) for k in WAYS}
    for d in dirs.values():
        os.makedirs(d, exist_ok=True)
        for name in names:
            Image.new("RGB", (8, 8)).save(os.path.join(d, name))
            bare_replace(os.path.join(d, name[:-4] + ".xml"), to_voc_bytes(anns[name]))

    def xml(way: str, i: int) -> str:
        return os.path.join(dirs[way], names[i][:-4] + ".xml")

    def bare(i: int) -> None:  # the bytes a save of this frame writes
        bare_replace(xml("bare_write_fsync_rename", i), to_voc_bytes(anns[names[i]]))

    def bare_dir(i: int) -> None:
        bare_replace(xml("bare_plus_dir_fsync", i), to_voc_bytes(anns[names[i]]), True)

    def voc(i: int) -> None:
        write_voc(anns[names[i]], xml("write_voc", i))

    def saver(way: str, history: str) -> Callable[[int], None]:
        with _history(history):
            dataset = Dataset(dirs[way])
            for name in names:
                dataset.load(name)  # the stamp of what is on disk, as the window holds it

        def save(i: int) -> None:
            with _history(history):
                ann = anns[names[i]]
                ann.verified = not ann.verified  # a real change every time
                dataset.save(names[i], ann)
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
    """(the window's save with its history, a bare write of the same bytes), each over every
    frame: the perf guard's. The saves' ``settle`` (the guard calls it untimed) waits for the
    worker's fsyncs, so none of them lands in the bare write's time."""
    w = _writers(folder, files, boxes)
    save, bare = w["save_with_history"], w["bare_write_fsync_rename"]

    def saves() -> None:
        for i in range(files):
            save(i)
    saves.settle = history_sync.wait_all  # type: ignore[attr-defined]

    def bares() -> None:
        for i in range(files):
            bare(i)
    return saves, bares


def measure(folder: str, files: int, boxes: int, repeat: int = 3) -> dict[str, float]:
    """Median ms per file of each way of writing in ``folder`` and the saves' ratios to the
    bare write of the same bytes. The ways take turns file by file (frame i bare, then saved,
    ...), ``repeat`` rounds over the frames: on a machine whose disk others use too, a burst
    of their writes meets every way alike, not one way's whole batch."""
    steps = _writers(folder, files, boxes)
    times: dict[str, list[float]] = {k: [] for k in steps}
    after = {k: [] for k in steps if k.startswith("save")}  # + the worker's fsyncs
    for _ in range(max(1, repeat)):
        for i in range(files):
            for key, fn in steps.items():
                t = time.perf_counter()
                fn(i)
                times[key].append(time.perf_counter() - t)
                if key in after:  # the worker's fsyncs end before the next way's write
                    history_sync.wait_all()
                    after[key].append(time.perf_counter() - t)
    out = {f"{k}_ms_per_file": round(statistics.median(v) * 1e3, 3) for k, v in times.items()}
    out.update({f"{k}_with_worker_ms_per_file": round(statistics.median(v) * 1e3, 3)
                for k, v in after.items()})
    floor = out["bare_write_fsync_rename_ms_per_file"]
    for k in ("bare_plus_dir_fsync", "write_voc", "save_no_history", "save_with_history"):
        out[f"{k}_to_bare"] = round(out[f"{k}_ms_per_file"] / floor, 2)
    out["save_with_history_to_bare_plus_dir_fsync"] = round(
        out["save_with_history_ms_per_file"] / out["bare_plus_dir_fsync_ms_per_file"], 2)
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
