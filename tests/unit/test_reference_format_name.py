"""The reference tool's JSON is called "reference" on the command line and in settings; the older
spellings createml-rel and createml_rel still work and mean the same."""

import os

import pytest

from labelimg_rel.cli import main


def _convert(demo, out, to: str) -> dict[str, bytes]:
    assert main(["convert", str(demo / "voc"), "--to", to, "-o", str(out)]) == 0
    # (.labelimg-rel/ beside them holds the history of what was written.)
    return {n: (out / n).read_bytes() for n in sorted(os.listdir(out)) if not n.startswith(".")}


def test_convert_to_reference_and_its_old_spellings_write_the_same_files(tmp_path, capsys):
    demo = tmp_path / "d"
    assert main(["demo", str(demo), "-n", "3", "--width", "320", "--height", "180"]) == 0
    assert main(["convert", str(demo / "labels"), "--to", "voc", "-o", str(demo / "voc"),
                 "--images", str(demo / "images")]) == 0
    written = _convert(demo, tmp_path / "ref", "reference")
    assert written and all(n.endswith(".json") for n in written)
    assert _convert(demo, tmp_path / "dash", "createml-rel") == written
    assert _convert(demo, tmp_path / "under", "createml_rel") == written
    capsys.readouterr()
    with pytest.raises(SystemExit):
        main(["convert", "--help"])
    assert "{voc,reference,yolo}" in capsys.readouterr().out  # the old spellings unlisted
    assert main(["convert", str(demo / "voc"), "--to", "createml", "-o", str(tmp_path / "x")]) \
        == 2


@pytest.mark.parametrize("spelling", ["reference", "createml_rel", "createml-rel"])
def test_suggest_and_propagate_take_every_spelling_of_the_reference_format(tmp_path, capsys,
                                                                          spelling):
    demo = tmp_path / "d"
    assert main(["demo", str(demo), "-n", "3", "--width", "320", "--height", "180"]) == 0
    common = [str(demo / "images"), "--save-dir", str(demo / "labels"), "--format"]
    assert main(["suggest", *common, spelling]) in (0, 1)  # dry runs: nothing written
    assert main(["propagate", *common, spelling, "--dry-run"]) in (0, 1)
    capsys.readouterr()
    assert main(["suggest", *common, "json"]) == 2
    assert "invalid choice: 'json'" in capsys.readouterr().err


def test_a_remembered_old_spelling_reads_as_reference(isolated_settings, tmp_path):
    from labelimg_rel.gui.settings import Preferences

    prefs = Preferences()
    prefs.remember_folder(str(tmp_path / "a"), save_format="createml_rel")
    prefs.remember_folder(str(tmp_path / "b"), save_format="createml-rel")
    prefs.remember_folder(str(tmp_path / "c"), save_format="voc")
    assert [prefs.folder(str(tmp_path / k)).save_format for k in "abc"] == \
        ["reference", "reference", "voc"]
    assert prefs.folder(str(tmp_path / "never")).save_format == ""


def test_the_old_module_name_reads_and_writes_the_same_files(tmp_path, two_cups):
    """Scripts written against formats.createml_rel keep working after the rename."""
    from conftest import make_image

    from labelimg_rel.formats import createml_rel, reference

    old, new = tmp_path / "old" / "a.json", tmp_path / "new" / "a.json"
    createml_rel.write_createml_rel([two_cups], old)
    reference.write_reference([two_cups], new)
    assert old.read_bytes() == new.read_bytes()
    images = [make_image(tmp_path / "img" / "a.jpg").rsplit("/", 1)[0]]
    assert createml_rel.read_createml_rel_single(new, images).relations == \
        reference.read_reference_single(old, images).relations
