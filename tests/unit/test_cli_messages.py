"""What the command line says when it is used wrong: one line, exit 2, and what to do."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import pytest
from PIL import Image

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def _one_line_exit_2(argv: list[str], capsys) -> str:
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.count("\n") == 1, captured.err
    return captured.err


def test_a_mistyped_command_is_an_unknown_command_with_the_nearest_one(tmp_path, capsys,
                                                                       monkeypatch):
    monkeypatch.chdir(tmp_path)
    err = _one_line_exit_2(["chek", str(tmp_path)], capsys)
    assert err.startswith("labelimg-rel: unknown command 'chek' (did you mean check?)")
    for command in ("check", "export", "poses", "calibrate", "propagate"):
        assert command in err
    assert "no such folder" not in err


def test_an_existing_folder_named_like_a_word_still_opens_in_the_window(tmp_path, capsys,
                                                                        monkeypatch):
    """Only a word that is no existing path is taken for a command: ``frames`` here is a folder,
    so it goes to the window (refused for an unknown option, before any window opens)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "frames").mkdir()
    err = _one_line_exit_2(["frames", "--no-such-option"], capsys)
    assert "unknown command" not in err and "unrecognized arguments" in err
    err = _one_line_exit_2(["./missing"], capsys)
    assert "no such folder" in err


@pytest.mark.parametrize(("argv", "missing"), [
    (["check"], "IMAGE_DIR"),
    (["poses", "check", "images"], "POSE_FILE"),
    (["export", "vg", "images"], "-o/--out"),
    (["export"], "FORMAT"),
    (["calibrate", "images", "poses.csv"], "--points, -o/--output"),
    (["extract", "run.bag"], "--topic, -o/--out"),
])
def test_a_missing_argument_is_one_line_naming_it_and_help(argv, missing, capsys):
    err = _one_line_exit_2(argv, capsys)
    prog = "labelimg-rel " + " ".join(w for w in argv if w in ("check", "poses", "export", "vg",
                                                                "calibrate", "extract"))
    assert f"missing {missing}" in err
    assert f"(see {prog} --help)" in err
    assert "usage:" not in err


def test_export_sgg_without_h5py_is_one_line_and_writes_nothing(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    Image.new("RGB", (64, 48)).save(folder / "a.png")
    ann = ImageAnnotation(filename="a.png", width=64, height=48)
    ann.add_box("cup", (2, 2, 20, 20))
    write_voc(ann, folder / "a.xml")
    out = tmp_path / "out"
    script = textwrap.dedent("""
        import sys
        sys.modules["h5py"] = None  # as if the [sgg] extra were not installed
        from labelimg_rel.cli import main
        sys.exit(main(sys.argv[1:]))
    """)
    run = subprocess.run([sys.executable, "-c", script, "export", "vg", str(folder), "-o",
                          str(out), "--sgg"], capture_output=True, text=True, timeout=60,
                         env=dict(os.environ, QT_QPA_PLATFORM="offscreen"))
    assert run.returncode == 2, run.stderr
    assert run.stderr.count("\n") == 1 and "Traceback" not in run.stderr
    assert run.stderr.startswith("labelimg-rel: --sgg needs h5py: pip install")
    assert not out.exists()
