"""``export vg --sgg`` is a drop-in Scene-Graph-Benchmark dataset: its loader, as it reads files
(image ``<image_id>.jpg`` per image_data entry, rows by h5 split), finds every image and box."""

import json
import os

import h5py
import numpy as np
import pytest
from PIL import Image

from labelimg_rel.cli import main
from labelimg_rel.export import MANIFEST_NAME
from labelimg_rel.export_sgb import NOTE_NAME, SGB_DROPPED_IDS, next_image_id
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation

# The loader's own list of VG originals it drops; our ids must never hit them.
LOADER_DROPS = {f"{i}.jpg" for i in (1592, 1722, 4616, 4617)}


def sgb_load(out, split_flag: int):
    """What SGB's VGDataset ends with for a split (train 0 / test 2): file names and pixel boxes,
    following its load_image_filenames and load_graphs (minus the VG-size assertion)."""
    info = json.loads((out / "image_data.json").read_text())
    names, kept = [], []
    for img in info:
        base = f"{img['image_id']}.jpg"
        if base in LOADER_DROPS:
            continue
        if os.path.exists(out / "images" / base):
            names.append(str(out / "images" / base))
            kept.append(img)
    with h5py.File(out / "VG-SGG-with-attri.h5", "r") as h5:
        mask = (h5["split"][:] == split_flag) & (h5["img_to_first_box"][:] >= 0)
        boxes = h5["boxes_1024"][:].astype(np.float64)
        first, last = h5["img_to_first_box"][:], h5["img_to_last_box"][:]
    assert len(names) == len(mask)  # what the relaxed assertion would have checked
    boxes[:, :2] -= boxes[:, 2:] / 2
    boxes[:, 2:] += boxes[:, :2]
    out_rows = []
    for i in np.flatnonzero(mask):
        scale = max(kept[i]["width"], kept[i]["height"]) / 1024
        out_rows.append((names[i], boxes[first[i]:last[i] + 1] * scale))
    return out_rows


@pytest.fixture
def frames(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    for i in range(6):
        name = f"{1650000000000000000 + i}.{'png' if i == 5 else 'jpg'}"
        Image.new("RGB", (320, 180), (40 * i, 90, 120)).save(folder / name)
        ann = ImageAnnotation(filename=name, width=320, height=180)
        ann.add_box("red container", (10 + i, 20, 90 + i, 70))
        ann.add_box("robot manipulator", (150, 30, 300, 170))
        ann.add_relation(1, "left of", 2)
        write_voc(ann, folder / (name.rsplit(".", 1)[0] + ".xml"))
    return folder


def test_sgb_finds_every_image_and_box(frames, tmp_path, capsys):
    out = tmp_path / "sgb"
    assert main(["export", "vg", str(frames), "-o", str(out), "--sgg", "--sgg-jpeg",
                 "--test-fraction", "0.34"]) == 0
    printed = capsys.readouterr().out
    assert "5 hard-linked, 1 converted to JPEG" in printed and NOTE_NAME in printed
    rows = sgb_load(out, 0) + sgb_load(out, 2)
    assert len(rows) == 6
    by_id = {d["image_id"]: d["file_name"] for d in
             json.loads((out / "image_data.json").read_text())}
    for path, boxes in rows:
        source = frames / by_id[int(os.path.basename(path)[:-4])]
        ann = read_voc(str(source).rsplit(".", 1)[0] + ".xml")
        want = np.array([b.rect for b in ann.boxes.values()], dtype=np.float64)
        assert np.abs(boxes - want).max() <= 2 * 320 / 1024 + 1e-9
        with Image.open(path) as img:
            assert img.format == "JPEG" and img.size == (320, 180)
        if source.suffix == ".jpg":
            assert os.stat(path).st_ino == os.stat(source).st_ino  # a hard link, not a copy
    note = (out / NOTE_NAME).read_text()
    assert str(out) in note and "108073" in note and "num_val_im" in note
    assert "images" in json.loads((out / MANIFEST_NAME).read_text())["files"]


def test_png_frames_are_not_converted_unless_asked_and_re_export_replaces_the_folder(
        frames, tmp_path, capsys):
    out = tmp_path / "sgb"
    assert main(["export", "vg", str(frames), "-o", str(out), "--sgg"]) == 0
    assert "SGB reads only .jpg" in capsys.readouterr().out
    assert sorted(os.listdir(out / "images"))[-1] == "6.png"
    before = {n: os.stat(frames / n).st_size for n in os.listdir(frames)}
    assert main(["export", "vg", str(frames), "-o", str(out), "--sgg", "--sgg-jpeg"]) == 0
    assert sorted(os.listdir(out / "images")) == [f"{i}.jpg" for i in range(1, 7)]
    assert {n: os.stat(frames / n).st_size for n in os.listdir(frames)} == before
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".sgb.")]


def test_image_ids_skip_the_ids_the_loader_drops():
    ids = [0]
    while ids[-1] < 5000:
        ids.append(next_image_id(ids[-1]))
    assert not SGB_DROPPED_IDS & set(ids)
    assert len(set(ids)) == len(ids) and ids[1:4] == [1, 2, 3]
    assert {f"{i}.jpg" for i in SGB_DROPPED_IDS} == LOADER_DROPS
