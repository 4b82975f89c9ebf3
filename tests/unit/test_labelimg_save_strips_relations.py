"""LabelImg's own save (LabelFile.save_pascal_voc_format, what Ctrl+S and Space run) drops our
relations, ids and robot position: ``check`` says so, and ``history FILE
--restore-relations`` puts them back on the matching boxes in one action."""

from __future__ import annotations

import pytest
from conftest import make_image

from labelimg_rel.cli import main
from labelimg_rel.dataset import Dataset
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.model import RobotPosition

pascal_voc_io = pytest.importorskip("libs.pascal_voc_io",
                                    reason="LabelImg is in the [interop] extra")
label_file = pytest.importorskip("libs.labelFile")


def _labelimg_verify_and_save(xml: str, image: str) -> None:
    """What LabelImg does on Space: read our file into its shapes, mark verified, save."""
    reader = pascal_voc_io.PascalVocReader(xml)
    shapes = [{"label": label, "points": points, "difficult": difficult}
              for label, points, _line, _fill, difficult in reader.get_shapes()]
    saver = label_file.LabelFile()
    saver.verified = True
    saver.save_pascal_voc_format(xml, shapes, image, None)


@pytest.fixture
def labelled(tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    dataset = Dataset(folder)
    ann = dataset.new_annotation("a.png")
    ann.add_box("red container", (0, 20, 110, 120))  # LabelImg moves a 0 to 1
    ann.add_box("orange container", (150, 30, 250, 200))
    ann.add_box("robot manipulator", (260, 100, 390, 290))
    ann.add_relation(1, "left of", 2)
    ann.add_relation(2, "right of", 1)
    ann.add_relation(3, "right of", 2)
    ann.add_relation(1, "left of", 3)
    ann.robot_position = RobotPosition(0.5, -0.1, 0.3, frame="base_link")
    dataset.save("a.png", ann)
    return folder, ann


def test_labelimg_save_is_reported_and_relations_come_back_on_the_same_boxes(labelled, capsys):
    folder, ours = labelled
    xml = str(folder / "a.xml")
    _labelimg_verify_and_save(xml, str(folder / "a.png"))
    stripped = (folder / "a.xml").read_text()
    assert "<relation>" not in stripped and "<id>" not in stripped
    assert "robot_position" not in stripped
    capsys.readouterr()

    assert main(["check", str(folder)]) == 1
    out = capsys.readouterr().out
    assert ("relations_lost: saved by another tool without relations: 4 relations can be "
            "restored") in out

    assert main(["history", xml]) == 1  # the table, and what the last line says was lost
    assert capsys.readouterr().out.splitlines()[-1].endswith(
        "4 relations can be restored from version #1 (window); `labelimg-rel history FILE "
        "--restore-relations`")

    assert main(["history", xml, "--restore-relations"]) == 0
    out = capsys.readouterr().out
    assert "box #1 'red container' = kept #1 (IoU 0.99)" in out  # LabelImg moved 0 -> 1
    assert "box #3 'robot manipulator' = kept #3 (IoU 1.00)" in out
    assert "restored 4 relation(s)" in out
    back = read_voc(xml)
    assert {r.key for r in back.relations.values()} == {r.key for r in ours.relations.values()}
    assert back.robot_position == ours.robot_position
    assert back.verified  # what LabelImg's verify said stays
    assert [label for label, *_ in pascal_voc_io.PascalVocReader(xml).get_shapes()] == [
        "red container", "orange container", "robot manipulator"]

    assert main(["check", str(folder)]) == 0  # nothing lost any more
    assert "relations_lost" not in capsys.readouterr().out


def test_relations_removed_in_our_own_window_are_not_reported_as_lost(labelled, capsys):
    folder, _ = labelled
    dataset = Dataset(folder)
    ann, _ = dataset.load("a.png")
    for rid in list(ann.relations):
        ann.remove_relation(rid)
    dataset.save("a.png", ann)
    assert main(["check", str(folder)]) == 0
    assert "relations_lost" not in capsys.readouterr().out
    assert main(["history", str(folder / "a.xml"), "--restore-relations"]) == 0
    assert "no relations were lost" in capsys.readouterr().out


def test_a_box_relabelled_in_labelimg_loses_only_its_own_relations(labelled, capsys):
    folder, _ = labelled
    xml = str(folder / "a.xml")
    text = (folder / "a.xml").read_text().replace("<name>orange container</name>",
                                                  "<name>plate</name>")
    (folder / "a.xml").write_text(text)
    _labelimg_verify_and_save(xml, str(folder / "a.png"))
    capsys.readouterr()
    assert main(["history", xml, "--restore-relations"]) == 0
    out = capsys.readouterr().out
    assert "box #2 'plate': no match in the kept version" in out
    assert "restored 1 relation(s)" in out and "3 name boxes no longer there" in out
    assert [r.key for r in read_voc(xml).relations.values()] == [(1, "left of", 3)]
