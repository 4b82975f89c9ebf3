"""Item 1 of issue 22: names that are not valid UTF-8 print as replacement characters under a
strict UTF-8 stdout (``PYTHONIOENCODING=utf-8``) and stay usable; no UnicodeEncodeError."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from fuzz_corpus import non_utf8_folder


def _run(*argv: str) -> subprocess.CompletedProcess[bytes]:
    env = dict(os.environ, PYTHONIOENCODING="utf-8", QT_QPA_PLATFORM="offscreen")
    return subprocess.run([sys.executable, "-m", "labelimg_rel", *argv], env=env,
                          capture_output=True, timeout=60, stdin=subprocess.DEVNULL)


@pytest.mark.skipif(sys.platform == "darwin", reason="macOS refuses non-UTF-8 file names")
@pytest.mark.parametrize("command", [["check"], ["stats"], ["check", "--json"],
                                     ["export", "vg"]])
def test_non_utf8_names_print_as_replacement_characters(tmp_path, command):
    folder = non_utf8_folder(tmp_path)
    argv = [*command, os.fsdecode(folder)]
    if command[0] == "export":
        argv = ["export", "vg", os.fsdecode(folder), "-o",
                os.fsdecode(bytes(tmp_path) + b"/out\xff")]
    res = _run(*argv)
    assert b"Traceback" not in res.stderr, res.stderr.decode(errors="replace")[-800:]
    assert res.returncode in (0, 1), res.stderr.decode(errors="replace")[-800:]
    text = (res.stdout + res.stderr).decode("utf-8")  # valid UTF-8 throughout
    if command == ["check"]:
        assert "\ufffd" in text  # the file names are shown, with replacement characters
    if command[0] == "export":
        assert os.path.exists(bytes(tmp_path) + b"/out\xff/objects.json")
