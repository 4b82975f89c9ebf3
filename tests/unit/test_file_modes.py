"""Saved files are readable by the team: modes follow the umask for new files and are kept for
replaced ones; read-only targets are refused; stray temp files of killed writes are swept."""

import os
import stat
import time

import pytest

from labelimg_rel import atomic
from labelimg_rel.cli import main
from labelimg_rel.errors import RefusedError
from labelimg_rel.formats.voc import read_voc, write_voc


@pytest.fixture
def umask():
    saved = os.umask(0o022)

    def set_mask(mask: int) -> None:
        os.umask(mask)

    yield set_mask
    os.umask(saved)


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.mark.parametrize("mask,file_mode,dir_mode", [(0o022, 0o644, 0o755),
                                                     (0o077, 0o600, 0o700),
                                                     (0o002, 0o664, 0o775)])
def test_new_files_and_export_folders_follow_the_umask(umask, tmp_path, two_cups, demo_data,
                                                       mask, file_mode, dir_mode):
    umask(mask)
    write_voc(two_cups, tmp_path / "new" / "a.xml")
    assert mode(tmp_path / "new" / "a.xml") == file_mode
    assert mode(tmp_path / "new") == dir_mode
    out = tmp_path / "vg"
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(out)]) == 0
    assert mode(out) == dir_mode
    assert {mode(out / n) for n in os.listdir(out)} == {file_mode}


def test_replaced_file_keeps_its_mode_and_a_previous_export_its_folder_mode(umask, tmp_path,
                                                                           two_cups, demo_data):
    umask(0o077)
    path = tmp_path / "a.xml"
    write_voc(two_cups, path)
    os.chmod(path, 0o664)
    two_cups.remove_box(1)
    write_voc(two_cups, path)
    assert mode(path) == 0o664
    out = tmp_path / "vg"
    args = ["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"], "-o", str(out)]
    assert main(args) == 0
    os.chmod(out, 0o750)
    assert main(args) == 0
    assert mode(out) == 0o750


def test_read_only_target_is_refused_and_left_alone(tmp_path, two_cups):
    path = tmp_path / "a.xml"
    write_voc(two_cups, path)
    os.chmod(path, 0o444)
    before = path.read_bytes()
    two_cups.remove_box(1)
    with pytest.raises(RefusedError, match="read-only"):
        write_voc(two_cups, path)
    assert path.read_bytes() == before and mode(path) == 0o444
    assert os.listdir(tmp_path) == ["a.xml"]


def test_stale_temp_files_are_swept_when_the_folder_is_next_written(tmp_path, two_cups,
                                                                    monkeypatch):
    monkeypatch.setattr(atomic, "_swept", set())
    old = tmp_path / ".a.xml.k2j4h1_x.tmp"  # what a SIGKILL between mkstemp and rename leaves
    fresh = tmp_path / ".b.xml.abcdefgh.tmp"  # maybe another process writing right now
    foreign = tmp_path / ".cache.tmp"  # not our naming
    for p in (old, fresh, foreign):
        p.write_text("partial")
    hour_ago = time.time() - 3600
    os.utime(old, (hour_ago, hour_ago))
    os.utime(foreign, (hour_ago, hour_ago))
    write_voc(two_cups, tmp_path / "c.xml")
    assert sorted(os.listdir(tmp_path)) == [".b.xml.abcdefgh.tmp", ".cache.tmp", "c.xml"]


def test_folders_of_a_killed_export_are_swept_only_when_they_hold_export_files(tmp_path,
                                                                               demo_data):
    partial = tmp_path / ".vg.partial-abc123"
    partial.mkdir()
    (partial / "objects.json").write_text("[")
    kept = tmp_path / ".vg.old-zzz"
    kept.mkdir()
    (kept / "thesis.tex").write_text("not ours")
    hour_ago = time.time() - 3600
    for p in (partial, kept):
        os.utime(p, (hour_ago, hour_ago))
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(tmp_path / "vg")]) == 0
    assert not partial.exists()
    assert (kept / "thesis.tex").read_text() == "not ours"


def test_a_symlinked_annotation_is_written_through_and_stays_a_link(tmp_path, two_cups):
    real = tmp_path / "store" / "a.xml"
    write_voc(two_cups, real)
    link = tmp_path / "labels" / "a.xml"
    link.parent.mkdir()
    link.symlink_to(real)
    two_cups.remove_box(1)
    write_voc(two_cups, link)
    assert link.is_symlink() and len(read_voc(real).boxes) == 2
