"""The command line: demo, convert, exit codes and one-line reasons."""

import json
import os
import subprocess
import sys

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc


def test_help_runs_as_a_module():
    out = subprocess.run([sys.executable, "-m", "labelimg_rel", "--help"], capture_output=True,
                         text=True, check=True).stdout
    assert "labelimg-rel" in out and "convert" in out


def test_demo_then_convert_round_trip(tmp_path, capsys):
    demo = tmp_path / "d"
    assert main(["demo", str(demo), "-n", "6", "--width", "480", "--height", "270"]) == 0
    labels = sorted(os.listdir(demo / "labels"))
    assert {os.path.splitext(n)[1] for n in labels} == {".json", ".xml"}
    assert len(os.listdir(demo / "images")) == 6
    assert main(["convert", str(demo / "labels"), "--to", "voc", "-o", str(tmp_path / "v"),
                 "--images", str(demo / "images")]) == 0
    assert "converted 5 file(s)" in capsys.readouterr().out
    assert main(["convert", str(tmp_path / "v"), "--to", "reference", "-o",
                 str(tmp_path / "j")]) == 0
    for name in labels:
        if name.endswith(".json"):
            original = json.loads((demo / "labels" / name).read_text())
            again = json.loads((tmp_path / "j" / name).read_text())
            assert again == original
    truth = read_voc(demo / "truth" / labels[0].replace(".json", ".xml"))
    assert len(truth.boxes) == 4 and len(truth.relations) == 12


def test_convert_reports_unreadable_input_and_exits_2(tmp_path, capsys):
    src = tmp_path / "src"
    src.mkdir()
    (src / "bad.xml").write_text("<annotation>")
    assert main(["convert", str(src), "--to", "voc", "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "bad.xml" in err and "well-formed" in err
    assert not (tmp_path / "o" / "bad.xml").exists()
    assert (src / "bad.xml").read_text() == "<annotation>"


def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys):
    assert main(["convert", str(tmp_path / "missing"), "--to", "voc", "-o", "x"]) == 2
    assert "no such folder" in capsys.readouterr().err
    assert main(["convert", str(tmp_path), "--to", "yaml", "-o", "x"]) == 2
    assert "invalid choice" in capsys.readouterr().err


def test_the_window_without_a_display_is_one_line(tmp_path):
    import pytest

    if not sys.platform.startswith("linux"):
        pytest.skip("X11/Wayland only")
    env = {k: v for k, v in os.environ.items()
           if k not in ("QT_QPA_PLATFORM", "DISPLAY", "WAYLAND_DISPLAY")}
    run = subprocess.run([sys.executable, "-m", "labelimg_rel", str(tmp_path)], env=env,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.startswith("labelimg-rel: no display") and run.stderr.count("\n") == 1
