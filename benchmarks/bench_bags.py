"""Bag reading speed and memory: python benchmarks/bench_bags.py [--messages N] [--frames M]

Builds, in a temporary folder (or --dir), a ROS 1 bag of N PoseStamped messages at 100 Hz and one
of M CompressedImage frames (640x480 photo-like JPEGs, ~20-50 KB), then reads the poses with
load_bag_poses and extracts the frames with extract_images. Each phase runs in a fresh process,
so its peak RSS (getrusage) is its own: the pose figure is the reader's, not the builder's.
Prints one JSON line. Needs the [ros] extra (rosbags).
"""

from __future__ import annotations

import argparse
import io
import json
import os
import resource
import shutil
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

T0 = 1_650_000_000_000_000_000
POSE = struct.Struct("<IIII9s7d")  # ROS 1 PoseStamped with frame_id "base_link"


def _rss_mb() -> float:
    return round(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, 1)


def build_poses(path: str, n: int) -> None:
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS1_NOETIC)
    with Writer(path) as w:
        conn = w.add_connection("/robot_pose", "geometry_msgs/msg/PoseStamped", typestore=ts)
        for i in range(n):
            ns = T0 + i * 10_000_000
            data = POSE.pack(i, ns // 10**9, ns % 10**9, 9, b"base_link", 0.5 + i * 1e-6, -0.1,
                             0.3, 0.0, 0.0, 0.0, 1.0)
            w.write(conn, ns + 1_500_000, data)


def _jpegs(count: int) -> list[bytes]:
    from PIL import Image

    rng = np.random.default_rng(0)
    yy, xx = np.mgrid[0:480, 0:640]
    out = []
    for k in range(count):
        base = np.stack([(xx + 7 * k) % 256, (yy * 0.5 + 3 * k) % 256,
                         (xx + yy) * 0.2 % 256], axis=2)
        px = np.clip(base + rng.normal(0, 7, base.shape), 0, 255).astype(np.uint8)
        buf = io.BytesIO()
        Image.fromarray(px).save(buf, format="JPEG", quality=75)
        out.append(buf.getvalue())
    return out


def build_frames(path: str, n: int) -> int:
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS1_NOETIC)
    jpegs = _jpegs(min(n, 40))  # distinct frames, cycled
    total = 0
    with Writer(path) as w:
        conn = w.add_connection("/camera/image/compressed", "sensor_msgs/msg/CompressedImage",
                                typestore=ts)
        for i in range(n):
            ns = T0 + i * 33_333_333
            jpeg = jpegs[i % len(jpegs)]
            total += len(jpeg)
            data = struct.pack("<IIII", i, ns // 10**9, ns % 10**9, 6) + b"camera" + \
                struct.pack("<I", 4) + b"jpeg" + struct.pack("<I", len(jpeg)) + jpeg
            w.write(conn, ns + 5_000_000, data)
    return total // max(n, 1)


def _cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def read_poses(path: str) -> dict[str, float]:
    from labelimg_rel.formats.rosbag import load_bag_poses

    base = _rss_mb()
    t, cpu = time.perf_counter(), _cpu_s()
    track = load_bag_poses(path, topic="/robot_pose")
    s, cpu = time.perf_counter() - t, _cpu_s() - cpu
    return {"poses": len(track), "poses_s": round(s, 3), "poses_per_s": round(len(track) / s),
            "poses_cpu_s": round(cpu, 3),
            "poses_rss_before_mb": base, "poses_peak_rss_mb": _rss_mb()}


def read_frames(path: str, out: str) -> dict[str, float]:
    from labelimg_rel.formats.rosbag import extract_images

    base = _rss_mb()
    t, cpu = time.perf_counter(), _cpu_s()
    report = extract_images(path, "/camera/image/compressed", out)
    s, cpu = time.perf_counter() - t, _cpu_s() - cpu
    return {"frames": report.written, "frames_s": round(s, 3), "frames_cpu_s": round(cpu, 3),
            "frames_per_s": round(report.written / s, 1), "frames_rss_before_mb": base,
            "frames_peak_rss_mb": _rss_mb()}


def _phase(*args: str) -> dict:
    out = subprocess.run([sys.executable, os.path.abspath(__file__), *args], check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--messages", type=int, default=1_000_000)
    p.add_argument("--frames", type=int, default=2_000)
    p.add_argument("--dir", help="work folder (default: a temporary one, removed after)")
    p.add_argument("--phase", choices=("build", "poses", "frames"), help=argparse.SUPPRESS)
    a = p.parse_args()
    folder = a.dir or tempfile.mkdtemp(prefix="bench_bags_")
    os.makedirs(folder, exist_ok=True)
    poses_bag = os.path.join(folder, f"poses_{a.messages}.bag")
    frames_bag = os.path.join(folder, f"frames_{a.frames}.bag")
    if a.phase == "build":
        t = time.perf_counter()
        if not os.path.exists(poses_bag):
            build_poses(poses_bag, a.messages)
        jpeg = 0
        if not os.path.exists(frames_bag):
            jpeg = build_frames(frames_bag, a.frames)
        print(json.dumps({"build_s": round(time.perf_counter() - t, 1), "jpeg_bytes": jpeg}))
        return
    if a.phase == "poses":
        print(json.dumps(read_poses(poses_bag)))
        return
    if a.phase == "frames":
        out = os.path.join(folder, "frames_out")
        shutil.rmtree(out, ignore_errors=True)
        print(json.dumps(read_frames(frames_bag, out)))
        return
    try:
        common = ["--messages", str(a.messages), "--frames", str(a.frames), "--dir", folder]
        row = _phase("--phase", "build", *common)
        row |= _phase("--phase", "poses", *common)
        row |= _phase("--phase", "frames", *common)
        row["poses_bag_mb"] = round(os.path.getsize(poses_bag) / 2**20, 1)
        row["frames_bag_mb"] = round(os.path.getsize(frames_bag) / 2**20, 1)
        row["peak_rss_mb"] = max(row["poses_peak_rss_mb"], row["frames_peak_rss_mb"])
        print(json.dumps(row))
    finally:
        if not a.dir:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
