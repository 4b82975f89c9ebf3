"""Messages that said the wrong thing: each says what is true, in one line."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation

T0 = 1_650_000_000_000_000_000


def _png() -> bytes:
    buf = io.BytesIO()
    Image.new("RGB", (64, 48), (90, 120, 150)).save(buf, "PNG")
    return buf.getvalue()


def test_a_json_file_given_as_poses_is_not_a_pose_table(tmp_path, capsys):
    images = tmp_path / "images"
    images.mkdir()
    (images / f"{T0}.png").write_bytes(_png())
    camera = tmp_path / "camera.json"
    camera.write_text(json.dumps({"format": "labelimg-rel-camera", "P": [[1, 0, 0, 0]] * 3}))
    assert main(["poses", "check", str(images), str(camera)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "camera.json: a JSON file, not a pose table" in err
    assert "among: {" not in err
    (tmp_path / "a.xml").write_text("<annotation/>")
    assert main(["export", "vg", str(images), "-o", str(tmp_path / "o"), "--poses",
                 str(tmp_path / "a.xml")]) == 2
    assert "an XML file, not a pose table" in capsys.readouterr().err


def test_only_verified_counts_the_labelled_images_not_the_unlabelled(tmp_path, capsys):
    """9 reference-JSON frames (which carry no verified flag) and 3 without any file."""
    folder = tmp_path / "frames"
    folder.mkdir()
    png = _png()
    for i in range(12):
        name = f"{T0 + i}.png"
        (folder / name).write_bytes(png)
        if i < 9:
            entry = [{"image": name, "annotations": [
                {"label": "cup", "coordinates": {"x": 10, "y": 10, "width": 8, "height": 8}}],
                "predicates": []}]
            (folder / name.replace(".png", ".json")).write_text(json.dumps(entry))
    code = main(["export", "vg", str(folder), "-o", str(tmp_path / "vg"), "--only-verified",
                 "--include-unlabelled"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "0 of 9 labelled images are verified; 9 are reference JSON files" in out
    assert "left out by choice: 3 unlabelled, 9 not verified" in out
    assert "--include-unlabelled has no effect with --only-verified" in out


def test_a_verified_frame_is_counted_among_the_labelled(tmp_path, capsys):
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(3):
        name = f"{T0 + i}.png"
        (folder / name).write_bytes(_png())
        ann = ImageAnnotation(filename=name, width=64, height=48, verified=i == 0)
        ann.add_box("cup", (2, 2, 20, 20))
        write_voc(ann, folder / name.replace(".png", ".xml"))
    (folder / f"{T0 + 9}.png").write_bytes(_png())
    assert main(["export", "vg", str(folder), "-o", str(tmp_path / "vg"), "--only-verified",
                 "--include-unlabelled"]) == 0
    assert "left out by choice: 1 unlabelled, 2 not verified" in capsys.readouterr().out
    data = json.loads((tmp_path / "vg" / "image_data.json").read_text())
    assert [d["file_name"] for d in data] == [f"{T0}.png"]


def test_output_cut_short_by_head_exits_quietly(tmp_path):
    images = tmp_path / "images"
    images.mkdir()
    png = _png()
    lines = ["timestamp,x,y,z"]
    for i in range(3000):  # --json output well beyond a pipe's buffer
        (images / f"{T0 + i * 10_000_000}.png").write_bytes(png)
        lines.append(f"{T0 + i * 10_000_000},{i * 0.001},0,0.3")
    (tmp_path / "poses.csv").write_text("\n".join(lines) + "\n")
    proc = subprocess.Popen([sys.executable, "-m", "labelimg_rel", "poses", "check",
                             str(images), str(tmp_path / "poses.csv"), "--json"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=dict(os.environ, QT_QPA_PLATFORM="offscreen"))
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.readline()  # what `| head -1` reads before it exits
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) in (0, 1)
    assert err == "", err


def _image_bag(folder) -> None:
    """A ROS 2 recording with 5 JPEG CompressedImage frames and a String topic."""
    pytest.importorskip("rosbags")
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS2_HUMBLE)
    t = ts.types
    buf = io.BytesIO()
    Image.new("RGB", (32, 24), (200, 10, 10)).save(buf, "JPEG")
    jpeg = np.frombuffer(buf.getvalue(), np.uint8)
    with Writer(folder, version=9, storage_plugin=StoragePlugin.SQLITE3) as w:
        img_c = w.add_connection("/camera/image/compressed", "sensor_msgs/msg/CompressedImage",
                                 typestore=ts)
        txt_c = w.add_connection("/status", "std_msgs/msg/String", typestore=ts)
        for k in range(5):
            ns = T0 + k * 100_000_000
            header = t["std_msgs/msg/Header"](
                stamp=t["builtin_interfaces/msg/Time"](sec=ns // 10**9, nanosec=ns % 10**9),
                frame_id="camera")
            msg = t["sensor_msgs/msg/CompressedImage"](header=header, format="jpeg",
                                                        data=jpeg)
            w.write(img_c, ns, ts.serialize_cdr(msg, msg.__msgtype__))
            text = t["std_msgs/msg/String"](data="ok")
            w.write(txt_c, ns, ts.serialize_cdr(text, text.__msgtype__))


def test_extract_of_a_non_image_topic_names_it_without_a_stray_comma(tmp_path, capsys):
    _image_bag(tmp_path / "run")
    assert main(["extract", str(tmp_path / "run"), "--topic", "/status", "-o",
                 str(tmp_path / "frames")]) == 2
    err = capsys.readouterr().err
    assert "topic /status (std_msgs/msg/String) is not an image (image topics: " \
           "/camera/image/compressed (CompressedImage, 5))" in err
    assert "image," not in err


def test_extract_that_writes_no_frame_leaves_no_empty_folder(tmp_path, capsys):
    _image_bag(tmp_path / "run")
    out = tmp_path / "frames"
    assert main(["extract", str(tmp_path / "run"), "--topic", "/camera/image/compressed",
                 "-o", str(out), "--start", "60"]) == 1
    assert "no frame written" in capsys.readouterr().err
    assert not out.exists()
    assert main(["extract", str(tmp_path / "run"), "--topic", "/camera/image/compressed",
                 "-o", str(out)]) == 0
    assert len(os.listdir(out)) == 5
