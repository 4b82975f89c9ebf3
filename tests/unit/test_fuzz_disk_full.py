"""Issue 22, items 13 and 18: a write that fails half-way (a full disk, simulated per process
with RLIMIT_FSIZE; a file name too long for the file system) leaves nothing behind, so the same
command can be run again, and the message names the file and what to do. ``convert`` calls
its own write failures "not written", not "unreadable"."""

from __future__ import annotations

import pytest
from fuzz_corpus import fsize_limit, tree_digest, vg_import_folder, voc
from fuzz_runner import cli_env, problems, run_cli

pytest.importorskip("resource")


def test_demo_on_a_full_disk_leaves_nothing_and_can_be_run_again(tmp_path):
    out = tmp_path / "demo"
    argv = ["demo", out, "-n", "3", "--width", "640", "--height", "480"]
    res = run_cli("demo", argv, cli_env(tmp_path), preexec=fsize_limit(8_000))
    assert not problems(res), problems(res)
    assert res.code == 2
    line = res.stderr.strip().splitlines()[-1]
    assert str(out) in line and "nothing written" in line and "free some space" in line
    assert not out.exists() and not list(tmp_path.glob(".demo.partial-*"))
    again = run_cli("demo", argv, cli_env(tmp_path))
    assert again.code == 0, again.stderr
    assert len(list((out / "images").iterdir())) == 3


def test_import_on_a_full_disk_writes_nothing_and_can_be_run_again(tmp_path):
    vg = vg_import_folder(tmp_path, big_objects=3000)
    out = tmp_path / "labels"
    out.mkdir()
    (out / "mine.xml").write_text(voc(), encoding="utf-8")
    before = tree_digest(out)
    argv = ["import", "vg", vg, "-o", out]
    res = run_cli("import", argv, cli_env(tmp_path), preexec=fsize_limit(100_000))
    assert not problems(res), problems(res)
    assert res.code == 2 and "img3.xml" in res.stderr
    assert tree_digest(out) == before  # not one of the three written
    again = run_cli("import", argv, cli_env(tmp_path))
    assert again.code == 0, again.stderr
    assert sorted(p.name for p in out.iterdir()) == [".labelimg-rel", "img1.xml", "img2.xml",
                                                     "img3.xml", "mine.xml"]  # + the history


def test_import_skips_and_lists_a_name_too_long_for_the_file_system(tmp_path):
    vg = vg_import_folder(tmp_path, long_name=True)
    out = tmp_path / "labels"
    res = run_cli("import", ["import", "vg", vg, "-o", out], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 1
    assert [ln for ln in res.stdout.splitlines() if "longer than the 255 bytes" in ln]
    assert sorted(p.name for p in out.iterdir()) == [".labelimg-rel", "img1.xml", "img3.xml"]


def test_convert_calls_its_own_write_failures_not_written(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "small.xml").write_text(voc(), encoding="utf-8")
    big = voc([(k + 1, f"obj{k}", 2, 2, 20, 20) for k in range(2000)], [])
    (src / "big.xml").write_text(big, encoding="utf-8")
    res = run_cli("convert", ["convert", src, "--to", "voc", "-o", tmp_path / "out"],
                  cli_env(tmp_path), preexec=fsize_limit(100_000))
    assert not problems(res), problems(res)
    assert res.code == 1
    assert "0 unreadable, 1 not written" in res.stdout
    assert [ln for ln in res.stderr.splitlines()
            if ln.startswith("not written:") and "big.xml" in ln]


def test_sgg_jpeg_export_on_a_full_disk_leaves_no_cut_jpeg(tmp_path):
    pytest.importorskip("h5py")
    from fuzz_corpus import big_png

    frames = tmp_path / "frames"
    frames.mkdir()
    (frames / "a.png").write_bytes(big_png(1200, 900))
    (frames / "a.xml").write_text(voc(size=(1200, 900, 3)), encoding="utf-8")
    out = tmp_path / "out"
    argv = ["export", "vg", frames, "--sgg", "--sgg-jpeg", "-o", out]
    res = run_cli("export", argv, cli_env(tmp_path), preexec=fsize_limit(9_000))
    assert not problems(res), problems(res)
    assert res.code == 2 and str(out) in res.stderr  # it was exit 0 with a cut 1.jpg
    assert not out.exists()
