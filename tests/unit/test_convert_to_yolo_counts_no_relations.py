"""``convert --to yolo`` writes no relation, so its summary must not count relations as
converted: it says how many were not kept and why (the source files keep them)."""

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def _source(tmp_path, relations: bool):
    src = tmp_path / "voc"
    src.mkdir()
    for stem in ("a", "b"):
        ann = ImageAnnotation(filename=f"{stem}.png", width=100, height=80)
        ann.add_box("cup", (10, 10, 40, 40))
        ann.add_box("plate", (50, 10, 90, 60))
        if relations:
            ann.add_relation(1, "left of", 2)
            ann.add_relation(2, "right of", 1)
        write_voc(ann, src / f"{stem}.xml")
    return src


def test_convert_to_yolo_summary_says_the_relations_were_not_kept(tmp_path, capsys):
    src = _source(tmp_path, relations=True)
    assert main(["convert", str(src), "--to", "yolo", "-o", str(tmp_path / "out")]) == 0
    summary = capsys.readouterr().out.strip().splitlines()[-1]
    assert summary.startswith("converted 2 file(s) to yolo")
    assert "4 boxes, 4 relations not kept: YOLO has no relations" in summary
    assert "4 relations," not in summary and "flagged" not in summary


def test_convert_to_yolo_without_relations_counts_none(tmp_path, capsys):
    src = _source(tmp_path, relations=False)
    assert main(["convert", str(src), "--to", "yolo", "-o", str(tmp_path / "out")]) == 0
    summary = capsys.readouterr().out.strip().splitlines()[-1]
    assert "4 boxes, 0 relations, 0 unreadable" in summary and "not kept" not in summary


def test_convert_to_voc_still_counts_the_relations_it_wrote(tmp_path, capsys):
    src = _source(tmp_path, relations=True)
    assert main(["convert", str(src), "--to", "voc", "-o", str(tmp_path / "out")]) == 0
    summary = capsys.readouterr().out.strip().splitlines()[-1]
    assert "4 boxes, 4 relations, 0 flagged" in summary
