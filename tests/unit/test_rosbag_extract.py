"""Camera frames out of real bags: names from header stamps, raw pixels kept, compressed bytes as
recorded, --every/--start/--end, no overwriting without --overwrite, and a folder that syncs
with the same bag's poses."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest

pytest.importorskip("rosbags")

from PIL import Image

from labelimg_rel.cli.bags import cmd_extract
from labelimg_rel.dataset import list_images
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.rosbag import extract_images, load_bag_poses
from labelimg_rel.sync import sync_images
from tests.unit.test_rosbag_poses import T0, BagWriter, bag_path, trajectory

RAW, COMP = "/camera/image_raw", "/camera/image/compressed"
FRAME = 100_000_000  # 10 Hz
H, W = 6, 8


def pixels(k: int, channels: int = 3) -> np.ndarray:
    rng = np.random.default_rng(k)
    shape = (H, W, channels) if channels > 1 else (H, W)
    return rng.integers(0, 256, shape, dtype=np.uint8)


def encoded(k: int, fmt: str) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(pixels(k)).save(buf, format=fmt)
    return buf.getvalue()


def raw_msg(w: BagWriter, ns: int, enc: str, px: np.ndarray, pad: int = 0):
    ch = 1 if px.ndim == 2 else px.shape[2]
    size = px.dtype.itemsize
    rows = px.reshape(H, W * ch * size) if size == 1 else \
        px.astype("<u2").view(np.uint8).reshape(H, W * 2)
    rows = np.concatenate([rows, np.zeros((H, pad), np.uint8)], axis=1)
    return w.t("sensor_msgs/msg/Image")(header=w.header(ns, "camera"), height=H, width=W,
                                        encoding=enc, is_bigendian=0, step=rows.shape[1],
                                        data=rows.ravel())


def comp_msg(w: BagWriter, ns: int, fmt: str, data: bytes):
    return w.t("sensor_msgs/msg/CompressedImage")(header=w.header(ns, "camera"), format=fmt,
                                                  data=np.frombuffer(data, np.uint8))


def write_camera_bag(path, kind: str, frames: int = 12, poses: bool = False):
    """Raw frames cycling rgb8, bgr8 (row padding), mono8, mono16; compressed jpeg and png;
    optionally 50 Hz poses. Returns {stamp: (encoding, expected RGB/L pixels or bytes)}."""
    raw, comp = {}, {}
    with BagWriter(path, kind) as w:
        for k in range(frames):
            ns = T0 + k * FRAME + 2_000_000 + k  # 2 ms after a pose, odd ns
            enc = ["rgb8", "bgr8", "mono8", "mono16"][k % 4]
            if enc == "rgb8":
                px = pixels(k)
                msg = raw_msg(w, ns, enc, px)
            elif enc == "bgr8":
                px = pixels(k)
                msg = raw_msg(w, ns, enc, px[:, :, ::-1].copy(), pad=5)
            elif enc == "mono8":
                px = pixels(k, 1)
                msg = raw_msg(w, ns, enc, px)
            else:
                px = (pixels(k, 1).astype(np.uint16) * 257 + 3)
                msg = raw_msg(w, ns, enc, px)
            raw[ns] = (enc, px)
            w.write(RAW, msg, ns + 9_000_000)
            fmt = "jpeg" if k % 2 == 0 else "png"
            data = encoded(k, "JPEG" if fmt == "jpeg" else "PNG")
            comp[ns] = (fmt, data)
            w.write(COMP, comp_msg(w, ns, fmt, data), ns + 9_000_000)
        if poses:
            xyz = trajectory(np.arange(frames * 5))
            for i in range(frames * 5):
                ns = T0 + i * 20_000_000
                w.write("/robot_pose", w.pose(ns, xyz[i]), ns + 1_000)
    return raw, comp


@pytest.mark.parametrize("kind", ["ros1", "sqlite3", "mcap"])
def test_raw_frames_pixels_and_names(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    raw, _ = write_camera_bag(path, kind)
    out = tmp_path / "images"
    report = extract_images(path, RAW, out)
    assert report.written == len(raw) and not report.skipped
    assert sorted(os.listdir(out)) == sorted(f"{ns}.png" for ns in raw)
    for ns, (enc, px) in raw.items():
        with Image.open(out / f"{ns}.png") as im:
            got = np.asarray(im)
            assert im.mode == {"mono8": "L", "mono16": "I;16"}.get(enc, "RGB")
        assert np.array_equal(got, px), enc
    assert any("16-bit" in n for n in report.notes)


@pytest.mark.parametrize("kind", ["ros1", "mcap"])
def test_compressed_frames_byte_identical(tmp_path, kind):
    path = bag_path(tmp_path, kind)
    _, comp = write_camera_bag(path, kind)
    out = tmp_path / "images"
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(out)]) == 0
    want = {f"{ns}{'.jpg' if fmt == 'jpeg' else '.png'}": data for ns, (fmt, data) in comp.items()}
    assert sorted(os.listdir(out)) == sorted(want)
    for name, data in want.items():
        assert (out / name).read_bytes() == data


def test_every_start_end(tmp_path, capsys):
    path = bag_path(tmp_path, "ros1")
    _, comp = write_camera_bag(path, "ros1", frames=20)
    stamps = sorted(comp)

    def names(folder) -> list[int]:
        return sorted(int(n.split(".")[0]) for n in os.listdir(folder))

    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "a"),
                        "--every", "3"]) == 0
    assert names(tmp_path / "a") == stamps[::3]
    # offsets from the first frame: [0.5 s, 1.5 s) holds frames 5..14
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "b"),
                        "--start", "0.5", "--end", "1.5"]) == 0
    assert names(tmp_path / "b") == stamps[5:15]
    # epoch seconds, exact to the nanosecond, with --every counted inside the window
    lo, hi = stamps[4], stamps[11]
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "c"),
                        "--start", f"{lo // 10**9}.{lo % 10**9:09d}",
                        "--end", f"{hi // 10**9}.{hi % 10**9:09d}", "--every", "2"]) == 0
    assert names(tmp_path / "c") == stamps[4:11:2]
    out = capsys.readouterr().out
    assert "left out by --every" in out and "outside --start/--end" in out
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "d"),
                        "--start", "0.5", "--end", f"{lo // 10**9}"]) == 2
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "d"),
                        "--every", "0"]) == 2
    assert not (tmp_path / "d").exists()


def test_refuses_to_overwrite(tmp_path, capsys):
    path = bag_path(tmp_path, "ros1")
    write_camera_bag(path, "ros1")
    out = tmp_path / "images"
    args = [str(path), "--topic", COMP, "-o", str(out)]
    assert cmd_extract(args) == 0
    victim = sorted(out.iterdir())[3]
    victim.write_bytes(b"my edited frame")
    before = {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.iterdir()}
    capsys.readouterr()
    assert cmd_extract(args) == 2
    err = capsys.readouterr().err
    assert "already exist" in err and "--overwrite" in err and err.count("\n") == 1
    assert {p.name: (p.read_bytes(), p.stat().st_mtime_ns) for p in out.iterdir()} == before
    # a raw extraction into the same folder collides on the stamps too (.png vs .jpg)
    assert cmd_extract([str(path), "--topic", RAW, "-o", str(out)]) == 2
    assert cmd_extract(args + ["--overwrite"]) == 0
    assert victim.read_bytes() != b"my edited frame"
    os.chmod(victim, 0o444)
    try:
        assert cmd_extract(args + ["--overwrite"]) == 2  # read-only: atomic_write refuses
        assert "read-only" in capsys.readouterr().err
    finally:
        os.chmod(victim, 0o644)


def test_unsupported_and_wrong_topics(tmp_path, capsys):
    path = bag_path(tmp_path, "ros1")
    with BagWriter(path, "ros1") as w:
        for k in range(3):
            msg = w.t("sensor_msgs/msg/Image")(header=w.header(T0 + k, "depth"), height=2,
                                               width=2, encoding="32FC1", is_bigendian=0,
                                               step=8, data=np.zeros(16, np.uint8))
            w.write("/depth", msg, T0 + k)
        w.write("/robot_pose", w.pose(T0, (1.0, 2.0, 3.0)), T0)
    out = tmp_path / "images"
    assert cmd_extract([str(path), "--topic", "/depth", "-o", str(out)]) == 1
    assert "3 skipped: encoding '32FC1' not supported" in capsys.readouterr().out
    assert cmd_extract([str(path), "--topic", "/robot_pose", "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "is not an image" in err and "/depth (Image, 3)" in err
    with pytest.raises(AnnotationFileError, match="no topic /nope"):
        extract_images(path, "/nope", out)


def test_corrupt_bag_one_line(tmp_path, capsys):
    path = bag_path(tmp_path, "ros1")
    write_camera_bag(path, "ros1")
    data = bytearray(path.read_bytes())
    path.write_bytes(bytes(data[:len(data) // 2]))
    assert cmd_extract([str(path), "--topic", COMP, "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("labelimg-rel: ") and err.count("\n") == 1 and str(path) in err
    assert not (tmp_path / "x").exists()


def test_extracted_folder_syncs_with_the_bag_poses(tmp_path):
    path = bag_path(tmp_path, "mcap")
    _, comp = write_camera_bag(path, "mcap", poses=True)
    out = tmp_path / "images"
    extract_images(path, COMP, out)
    track = load_bag_poses(path, topic="/robot_pose")
    names = list_images(str(out))
    res, known = sync_images(names, track)
    assert known.all() and res.matched.all()
    k = (np.array([int(n.split(".")[0]) for n in names]) - T0) // FRAME
    assert np.array_equal(res.xyz, trajectory(k * 5))
    assert np.allclose(res.dt_ns, -(2_000_000 + k))
