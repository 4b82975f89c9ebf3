"""The dataset names SGB_README.md tells the user to train with are ones Scene-Graph-Benchmark's
``DatasetCatalog.get`` accepts, and the default export has the test split the note names."""

from __future__ import annotations

import re

import h5py
from PIL import Image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def catalog_get(name: str, datasets: dict[str, dict]) -> dict:
    """SGB's routing rule (maskrcnn_benchmark/config/paths_catalog.py, DatasetCatalog.get),
    restated: "coco" and "voc" names go to other loaders first; a name with "VG" (or "GQA") is
    "<entry>_<split>" split at its last "_", the entry must be in DATASETS and the split one of
    train/val/test; anything else is "Dataset not available"."""
    if "coco" in name or "voc" in name:
        raise RuntimeError(f"{name}: routed to the COCO/VOC loader")
    if "VG" in name or "GQA" in name:
        entry, split = name[:name.rfind("_")], name[name.rfind("_") + 1:]
        if entry not in datasets or split not in {"train", "val", "test"}:
            raise AssertionError(f"{name}: no entry {entry!r} or split {split!r}")
        return dict(datasets[entry], split=split, factory="VGDataset")
    raise RuntimeError(f"Dataset not available: {name}")


def _frames(folder, n=10):
    folder.mkdir()
    for i in range(n):
        name = f"{1650000000000000000 + i}.jpg"
        Image.new("RGB", (64, 48), (20 * i, 90, 120)).save(folder / name)
        ann = ImageAnnotation(filename=name, width=64, height=48)
        ann.add_box("cup", (2, 2, 20, 20))
        ann.add_box("bowl", (30, 2, 60, 40))
        ann.add_relation(1, "left of", 2)
        write_voc(ann, folder / name.replace(".jpg", ".xml"))
    return folder


def _names_in(note: str) -> tuple[dict[str, dict], dict[str, str]]:
    entry = re.search(r'^\s+"(\w+)": \{(.*?)\}', note, flags=re.S | re.M)
    assert entry is not None, note
    attrs = dict(re.findall(r'"(\w+)": "([^"]+)"', entry.group(2)))
    used = dict(re.findall(r"DATASETS\.(TRAIN|VAL|TEST) \"\('(\w+)',\)\"", note))
    return {entry.group(1): attrs}, used


def test_sgb_catalog_accepts_the_names_sgb_readme_gives(tmp_path, capsys):
    out = tmp_path / "sgb"
    assert main(["export", "vg", str(_frames(tmp_path / "frames")), "-o", str(out),
                 "--sgg"]) == 0
    capsys.readouterr()
    note = (out / "SGB_README.md").read_text()
    datasets, used = _names_in(note)
    assert set(used) == {"TRAIN", "VAL", "TEST"}, used
    for role, name in used.items():
        got = catalog_get(name, datasets)
        assert got["split"] == role.lower()
        assert got["roidb_file"] == str(out / "VG-SGG-with-attri.h5")
    # The old name is what SGB refused.
    try:
        catalog_get("robot_vg_train", {"robot_vg": {}})
    except RuntimeError as exc:
        assert "Dataset not available" in str(exc)


def test_default_export_has_the_test_split_the_note_names(tmp_path, capsys):
    out = tmp_path / "sgb"
    assert main(["export", "vg", str(_frames(tmp_path / "frames")), "-o", str(out),
                 "--sgg"]) == 0
    capsys.readouterr()
    with h5py.File(out / "VG-SGG-with-attri.h5", "r") as h5:
        split = h5["split"][:]
    assert int((split == 2).sum()) == 2 and int((split == 0).sum()) == 8
    note = (out / "SGB_README.md").read_text()
    assert "8 train and 2 test images" in note
    assert "visual_genome.py" in note and "num_val_im=5000" in note


def test_an_export_without_test_split_does_not_recommend_one(tmp_path, capsys):
    out = tmp_path / "sgb"
    assert main(["export", "vg", str(_frames(tmp_path / "frames")), "-o", str(out), "--sgg",
                 "--test-fraction", "0"]) == 0
    capsys.readouterr()
    note = (out / "SGB_README.md").read_text()
    _datasets, used = _names_in(note)
    assert set(used) == {"TRAIN", "VAL"}
    assert "no test split" in note and "--test-fraction 0.2" in note
