"""``export coco --poses``: each image's robot position synced from a pose file, as ``export
vg --poses`` does; a position already in the annotation file wins, an image with no pose
within the tolerance stays null. Read back with pycocotools."""

import json

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation, RobotPosition

coco_api = pytest.importorskip("pycocotools.coco", reason="pycocotools is in the [interop] extra")
T0 = 1_650_000_000_000_000_000


def _folder(tmp_path):
    images = tmp_path / "images"
    stamps = [T0, T0 + 100_000_000, T0 + 200_000_000, T0 + 5_000_000_000]
    for k, stamp in enumerate(stamps):
        ann = ImageAnnotation(filename=f"{stamp}.png", width=80, height=60)
        ann.add_box("cup", (10, 10, 30 + k, 40))
        if k == 2:  # the file's own position is the one exported
            ann.robot_position = RobotPosition(9.0, 9.0, 9.0, frame="tool0", stamp_ns=stamp)
        make_image(images / ann.filename, (80, 60))
        write_voc(ann, images / f"{stamp}.xml")
    poses = tmp_path / "poses.csv"
    poses.write_text("timestamp,x,y,z\n" + "".join(
        f"{T0 + k * 50_000_000 + 2_000_000},{k}.5,-{k},0.25\n" for k in range(10)))
    return images, poses, stamps


def test_export_coco_poses_writes_the_synced_robot_position_of_each_image(tmp_path, capsys):
    images, poses, stamps = _folder(tmp_path)
    out = tmp_path / "coco.json"
    assert main(["export", "coco", str(images), "--poses", str(poses), "-o", str(out)]) == 0
    said = capsys.readouterr().out
    assert f"robot position for 3 of 4 image(s): 2 synced from {poses}" in said
    coco = coco_api.COCO(str(out))
    by_name = {img["file_name"]: img for img in coco.loadImgs(coco.getImgIds())}
    assert len(coco.getAnnIds()) == 4  # the boxes are there as before
    got = [by_name[f"{s}.png"]["robot_position"] for s in stamps]
    assert got[0] == {"x": 0.5, "y": 0.0, "z": 0.25, "frame": None, "stamp_ns": T0 + 2_000_000}
    assert got[1] == {"x": 2.5, "y": -2.0, "z": 0.25, "frame": None,
                      "stamp_ns": T0 + 102_000_000}
    assert got[2] == {"x": 9.0, "y": 9.0, "z": 9.0, "frame": "tool0", "stamp_ns": stamps[2]}
    assert got[3] is None  # 4.5 s after the last pose: not snapped to it


def test_export_coco_without_poses_leaves_positions_as_the_files_hold_them(tmp_path):
    images, _poses, _stamps = _folder(tmp_path)
    out = tmp_path / "coco.json"
    assert main(["export", "coco", str(images), "-o", str(out)]) == 0
    positions = [img["robot_position"] for img in json.loads(out.read_text())["images"]]
    assert [p is not None for p in positions] == [False, False, True, False]


def test_export_coco_refuses_a_missing_pose_file_in_one_line(tmp_path, capsys):
    images, _poses, _stamps = _folder(tmp_path)
    out = tmp_path / "coco.json"
    assert main(["export", "coco", str(images), "--poses", str(tmp_path / "nope.csv"),
                 "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope.csv" in err[0]
    assert not out.exists()


@pytest.mark.parametrize("target", ["poses", "annotation"])
def test_export_coco_never_writes_over_its_own_inputs(tmp_path, capsys, target):
    images, poses, stamps = _folder(tmp_path)
    out = poses if target == "poses" else images / f"{stamps[0]}.xml"
    before = out.read_bytes()
    assert main(["export", "coco", str(images), "--poses", str(poses), "-o", str(out),
                 "--overwrite"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(out) in err[0] and "name another export file" in err[0]
    assert out.read_bytes() == before
