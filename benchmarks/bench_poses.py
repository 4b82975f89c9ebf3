"""Pose loading and sync speed: python benchmarks/bench_poses.py [--rows N] [--images M]

Writes a `rostopic echo -p` PoseStamped CSV of N rows at 100 Hz (reused if present), loads it, and
syncs M image stamps at 5 Hz with jitter. Prints one JSON line with the figures.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import tempfile
import time

import numpy as np

from labelimg_rel.formats.poses import load_poses
from labelimg_rel.sync import sync

T0 = 1_650_000_000_000_000_000


def write_csv(path: str, rows: int) -> None:
    header = ("%time,field.header.seq,field.header.stamp,field.header.frame_id,"
              "field.pose.position.x,field.pose.position.y,field.pose.position.z,"
              "field.pose.orientation.x,field.pose.orientation.y,field.pose.orientation.z,"
              "field.pose.orientation.w\n")
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(header)
        chunk = 100_000
        for start in range(0, rows, chunk):
            i = np.arange(start, min(rows, start + chunk))
            stamps = T0 + i * 10_000_000
            lines = [f"{s + 1_500_000},{k},{s},base_link,{0.5 + k * 1e-6:.6f},-0.1,0.3,0,0,0,1\n"
                     for k, s in zip(i.tolist(), stamps.tolist(), strict=True)]
            fh.write("".join(lines))


def run(rows: int, images: int, folder: str) -> dict[str, float]:
    path = os.path.join(folder, f"poses_{rows}.csv")
    if not os.path.exists(path):
        write_csv(path, rows)
    t = time.perf_counter()
    track = load_poses(path)
    load_s = time.perf_counter() - t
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
    return {"rows": len(track), "images": int(len(stamps)), "load_s": round(load_s, 3),
            "load_rows_per_s": round(len(track) / load_s), "sync_ms": round(sync_s * 1e3, 2),
            "sync_interpolate_ms": round(interp_s * 1e3, 2),
            "matched": int(res.matched.sum()),
            "file_mb": round(os.path.getsize(path) / 2**20, 1),
            "max_rss_mb": round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--rows", type=int, default=1_000_000)
    p.add_argument("--images", type=int, default=100_000)
    p.add_argument("--dir", default=os.path.join(tempfile.gettempdir(), "labelimg_rel_bench"))
    a = p.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    print(json.dumps(run(a.rows, a.images, a.dir)))


if __name__ == "__main__":
    main()
