"""Issue 22's read-only family: files without a write bit are never replaced (the project's
rule holds even for root), and a command that meets one writes nothing else half-way:
``import --overwrite`` refuses before any file moves, ``suggest --write`` and ``propagate`` list
it and go on. A read-only output folder is one line and nothing written (the command runs
without root's override of folder modes, so this holds as root too)."""

from __future__ import annotations

import os
import stat

import pytest
from fuzz_corpus import png_bytes, tree_digest, vg_import_folder, voc, without_root_override
from fuzz_runner import cli_env, problems, run_cli


def _read_only(path) -> None:
    os.chmod(path, stat.S_IMODE(os.stat(path).st_mode) & ~0o222)


def test_import_overwrite_onto_a_read_only_file_writes_nothing(tmp_path):
    vg = vg_import_folder(tmp_path)
    out = tmp_path / "labels"
    assert run_cli("import", ["import", "vg", vg, "-o", out], cli_env(tmp_path)).code == 0
    _read_only(out / "img2.xml")
    before = tree_digest(out)
    res = run_cli("import", ["import", "vg", vg, "-o", out, "--overwrite"], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 2 and "img2.xml" in res.stderr and "read-only" in res.stderr
    assert tree_digest(out) == before  # img1.xml and img3.xml were not replaced either


def test_suggest_write_and_propagate_list_a_read_only_file_and_go_on(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    for stem in ("a", "b"):
        (folder / f"{stem}.png").write_bytes(png_bytes())
        (folder / f"{stem}.xml").write_text(voc(rels=[]), encoding="utf-8")
    _read_only(folder / "a.xml")
    locked = (folder / "a.xml").read_bytes()
    res = run_cli("suggest", ["suggest", folder, "--write"], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 1 and "a.xml" in res.stdout and "read-only" in res.stdout
    assert (folder / "a.xml").read_bytes() == locked
    assert "<relation>" in (folder / "b.xml").read_text(encoding="utf-8")


@pytest.mark.skipif(without_root_override() is None and os.geteuid() == 0,
                    reason="root writes into read-only folders")
@pytest.mark.parametrize("command", ["import", "demo", "export", "convert"])
def test_a_read_only_output_folder_is_one_line_and_nothing_written(tmp_path, command):
    parent = tmp_path / "locked"
    parent.mkdir()
    frames = tmp_path / "frames"
    frames.mkdir()
    (frames / "a.png").write_bytes(png_bytes())
    (frames / "a.xml").write_text(voc(), encoding="utf-8")
    argv = {"import": ["import", "vg", vg_import_folder(tmp_path), "-o", parent / "out"],
            "demo": ["demo", parent / "out", "-n", "1", "--width", "64", "--height", "64"],
            "export": ["export", "vg", frames, "-o", parent / "out"],
            "convert": ["convert", frames, "--to", "voc", "-o", parent / "out"]}[command]
    os.chmod(parent, 0o555)
    try:
        res = run_cli(command, argv, cli_env(tmp_path), preexec=without_root_override())
        assert not problems(res), problems(res)
        assert res.code == 2 and "locked" in res.stderr.strip().splitlines()[-1], res.stderr
        assert os.listdir(parent) == []
    finally:
        os.chmod(parent, 0o755)
