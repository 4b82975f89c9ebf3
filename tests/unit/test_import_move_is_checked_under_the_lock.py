"""``import vg`` writes all or nothing, and its move into place is one locked step with the
check: a file another writer created after the import looked is not replaced (listed as a
conflict, the command exits 1), the others are written and kept in the history."""

from __future__ import annotations

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.history import versions
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.staged_writes import StagedFolder


def _ann(name: str, label: str) -> ImageAnnotation:
    ann = ImageAnnotation(filename=name, width=64, height=48)
    ann.add_box(label, (1, 1, 20, 20))
    return ann


def test_a_file_created_during_the_import_is_not_replaced(tmp_path):
    out = tmp_path / "labels"
    out.mkdir()
    with StagedFolder(str(out), writer="import", replace=False) as stage:
        write_voc(_ann("a.png", "mine"), stage.path("a.xml"))
        write_voc(_ann("a.png", "theirs"), out / "a.xml")  # another writer, before the move
        write_voc(_ann("b.png", "mine"), stage.path("b.xml"))
    assert [c.path for c in stage.conflicts] == [str(out / "a.xml")]
    assert "not overwritten" in stage.conflicts[0].reason
    assert [b.label for b in read_voc(out / "a.xml").boxes.values()] == ["theirs"]
    assert [b.label for b in read_voc(out / "b.xml").boxes.values()] == ["mine"]
    assert [v.writer for v in versions(str(out / "b.xml"))] == ["import"]
    assert versions(str(out / "a.xml")) == []


def test_with_overwrite_the_replaced_file_is_kept_in_the_history(tmp_path):
    out = tmp_path / "labels"
    out.mkdir()
    write_voc(_ann("a.png", "theirs"), out / "a.xml")
    with StagedFolder(str(out), writer="import", replace=True) as stage:
        write_voc(_ann("a.png", "mine"), stage.path("a.xml"))
    assert not stage.conflicts
    assert [b.label for b in read_voc(out / "a.xml").boxes.values()] == ["mine"]
    assert [(v.writer, v.boxes) for v in versions(str(out / "a.xml"))] == [
        ("import", 1), ("outside", 1)]
