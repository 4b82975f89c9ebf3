"""stats and check count the boxes of every readable format alike: VOC, YOLO (beside its
classes.txt) and labelme, in one folder."""

import json

from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def _mixed_folder(tmp_path):
    folder = tmp_path / "img"
    for stem in ("a", "b", "c"):
        make_image(folder / f"{stem}.png", (100, 50))
    ann = ImageAnnotation(filename="a.png", width=100, height=50)
    ann.add_box("cup", (1, 1, 20, 20))
    write_voc(ann, folder / "a.xml")
    (folder / "classes.txt").write_text("plate\ncup\n")
    (folder / "b.txt").write_text("0 0.5 0.5 0.2 0.2\n0 0.2 0.2 0.1 0.1\n")
    (folder / "c.json").write_text(json.dumps(
        {"shapes": [{"label": "spoon", "points": [[1, 2], [30, 40]], "shape_type": "rectangle"}],
         "imagePath": "c.png", "imageWidth": 100, "imageHeight": 50}))
    return folder


def test_stats_counts_the_boxes_of_voc_yolo_and_labelme_files(tmp_path, capsys):
    assert main(["stats", str(_mixed_folder(tmp_path))]) == 0
    out = capsys.readouterr().out
    assert out.startswith("3 images: 3 labelled")
    assert "4 boxes" in out
    counts = {line.split(None, 1)[1]: int(line.split()[0]) for line in out.splitlines()
              if line.startswith("   ")}
    assert counts == {"plate": 2, "cup": 1, "spoon": 1}


def test_check_reviews_yolo_and_labelme_files_like_voc_files(tmp_path, capsys):
    assert main(["check", str(_mixed_folder(tmp_path))]) == 1
    out = capsys.readouterr().out
    assert "c.json: unknown_label: spoon #1" in out  # a labelme box, reviewed
    assert "b.txt: unknown_label: plate #1" in out  # a YOLO box, reviewed
    assert "4 issue(s) in 3 of 3 annotated file(s)" in out
