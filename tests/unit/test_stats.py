"""``labelimg-rel stats`` against a small dataset counted by hand."""

import json

from PIL import Image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image


def _dataset(tmp_path):
    folder = tmp_path / "imgs"
    for i in range(5):
        make_image(folder / f"{1650000000000000000 + i * 200_000_000}.png", (64, 48))
    names = sorted(p.name for p in folder.iterdir())
    a = ImageAnnotation(filename=names[0], width=64, height=48, verified=True)
    a.add_box("cup", (1, 1, 10, 10))
    a.add_box("cup", (20, 1, 30, 10))
    a.add_box("robot", (40, 20, 60, 40))
    a.add_relation(1, "left of", 2)
    a.add_relation(1, "left of", 3)
    a.add_relation(3, "right of", 1)
    b = ImageAnnotation(filename=names[1], width=64, height=48)
    b.add_box("robot", (1, 1, 10, 10))
    b.add_box("cup", (20, 1, 30, 10))
    b.add_relation(1, "left of", 2)
    b.add_relation(2, "left of", 1)  # contradicts the first: an issue
    write_voc(a, folder / (names[0][:-4] + ".xml"))
    write_voc(b, folder / (names[1][:-4] + ".xml"))
    (folder / (names[2][:-4] + ".xml")).write_text("<annotation>")  # unreadable
    return folder


def test_counts_match_a_hand_count(tmp_path, capsys):
    folder = _dataset(tmp_path)
    poses = tmp_path / "poses.csv"
    poses.write_text("timestamp,x,y,z\n1650000000000000000,0,0,0\n1650000000200000000,1,1,1\n")
    classes = tmp_path / "classes.txt"
    classes.write_text("cup\nrobot\n")
    assert main(["stats", str(folder), "--json", "--poses", str(poses), "--classes",
                 str(classes)]) == 1  # one unreadable
    st = json.loads(capsys.readouterr().out)
    assert (st["images"], st["labelled"], st["verified"], st["with_issues"],
            st["unreadable"]) == (5, 2, 1, 1, 1)
    assert st["classes"] == {"cup": 3, "robot": 2}
    assert st["predicates"] == {"left of": 4, "right of": 1}
    assert {(t["subject"], t["predicate"], t["object"]): t["count"] for t in st["triples"]} == {
        ("cup", "left of", "cup"): 1, ("cup", "left of", "robot"): 2,
        ("robot", "right of", "cup"): 1, ("robot", "left of", "cup"): 1}
    assert st["boxes_per_image"] == {"min": 2, "median": 2.5, "mean": 2.5, "max": 3}
    assert st["relations_per_image"] == {"min": 2, "median": 2.5, "mean": 2.5, "max": 3}
    assert st["predicate_long_tail"] == {"relations": 5, "head": "left of", "head_share": 0.8,
                                         "for_50": 1, "for_90": 2}
    assert st["poses_matched"] == 2


def test_plot_is_written_once_and_not_replaced_without_overwrite(tmp_path, capsys):
    folder = _dataset(tmp_path)
    out = tmp_path / "stats.png"
    assert main(["stats", str(folder), "--plot", str(out)]) == 1
    assert f"wrote {out}" in capsys.readouterr().out
    with Image.open(out) as img:
        assert img.format == "PNG" and img.width == 900
    before = out.read_bytes()
    assert main(["stats", str(folder), "--plot", str(out)]) == 2
    assert "already exist" in capsys.readouterr().err
    assert out.read_bytes() == before
