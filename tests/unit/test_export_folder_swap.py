"""Issue 22, item 16: replacing a previous export is atomic where the platform allows it
(renameat2 RENAME_EXCHANGE on Linux); killed between the two renames of the fallback, the next
run restores the previous export from the hidden folder; ``--overwrite`` killed mid-way leaves
no manifest vouching for a mix of old and new files; a mount point is refused in one line."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest
from fuzz_corpus import png_bytes, voc
from fuzz_runner import cli_env, problems, run_cli

from labelimg_rel import folder_swap
from labelimg_rel.export import MANIFEST_NAME, read_manifest

# Runs the CLI with os.rename / os.replace / the old folder's cleanup killing the process at
# the N-th call: argv = mode (exchange|fallback), hook, N, CLI arguments...
KILLER = textwrap.dedent("""
    import os, signal, sys
    import labelimg_rel.export as export
    import labelimg_rel.folder_swap as fs
    mode, hook, nth = sys.argv[1], sys.argv[2], int(sys.argv[3])
    if mode == "fallback":
        fs._RENAMEAT2 = None
    calls = [0]
    def wrap(real):
        def call(*a, **k):
            calls[0] += 1
            if calls[0] == nth:
                os.kill(os.getpid(), signal.SIGKILL)
            return real(*a, **k)
        return call
    if hook == "rename":
        os.rename = wrap(os.rename)
    elif hook == "replace":
        os.replace = wrap(os.replace)
    else:
        export._remove_own = wrap(export._remove_own)
    from labelimg_rel.cli import main
    sys.exit(main(sys.argv[4:]))
""")


def _frames(tmp_path, label: str):
    folder = tmp_path / "frames"
    folder.mkdir(exist_ok=True)
    (folder / "a.png").write_bytes(png_bytes())
    (folder / "a.xml").write_text(voc([(1, label, 2, 2, 20, 20), (2, "bowl", 30, 10, 60, 40)]),
                                  encoding="utf-8")
    return folder


def _labels(out) -> list[str]:
    return [o["names"][0] for entry in json.loads((out / "objects.json").read_text())
            for o in entry["objects"]]


def _killed(tmp_path, mode: str, hook: str, nth: int, *argv: object) -> int:
    proc = subprocess.run([sys.executable, "-c", KILLER, mode, hook, str(nth),
                           *map(str, argv)], env=cli_env(tmp_path), capture_output=True,
                          timeout=60, stdin=subprocess.DEVNULL)
    return proc.returncode


@pytest.mark.skipif(folder_swap._RENAMEAT2 is None, reason="no renameat2 here")
def test_exchange_swaps_two_folders_in_one_call(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir(), b.mkdir()
    (a / "x").write_text("in a"), (b / "y").write_text("in b")
    assert folder_swap.exchange(str(a), str(b))
    assert (a / "y").read_text() == "in b" and (b / "x").read_text() == "in a"


@pytest.mark.skipif(folder_swap._RENAMEAT2 is None, reason="no renameat2 here")
def test_export_killed_after_the_exchange_leaves_the_new_export_whole(tmp_path):
    frames, out = _frames(tmp_path, "cup"), tmp_path / "out"
    assert run_cli("export", ["export", "vg", frames, "-o", out], cli_env(tmp_path)).code == 0
    _frames(tmp_path, "mug")
    code = _killed(tmp_path, "exchange", "cleanup", 1, "export", "vg", frames, "-o", out)
    assert code == -signal.SIGKILL
    assert _labels(out) == ["mug", "bowl"] and read_manifest(str(out)) is not None


def test_export_killed_between_the_fallback_renames_is_restored_by_the_next_run(tmp_path):
    frames, out = _frames(tmp_path, "cup"), tmp_path / "out"
    assert run_cli("export", ["export", "vg", frames, "-o", out], cli_env(tmp_path)).code == 0
    _frames(tmp_path, "mug")
    code = _killed(tmp_path, "fallback", "rename", 2, "export", "vg", frames, "-o", out)
    assert code == -signal.SIGKILL
    assert not out.exists()  # the previous export sits in the hidden folder
    hidden = [p for p in tmp_path.iterdir() if p.name.startswith(".out.old-")]
    assert len(hidden) == 1 and _labels(hidden[0]) == ["cup", "bowl"]
    res = run_cli("export", ["export", "vg", frames, "-o", out], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 0 and "restored" in res.stdout
    assert _labels(out) == ["mug", "bowl"]
    # the hidden folder is gone; the killed run's own partial folder is swept once a minute old
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.old-")]


def test_overwrite_killed_mid_way_leaves_no_manifest_over_mixed_files(tmp_path):
    frames, out = _frames(tmp_path, "cup"), tmp_path / "out"
    out.mkdir()
    (out / "theirs.txt").write_text("keep me")
    argv = ["export", "vg", frames, "-o", out, "--overwrite"]
    assert run_cli("export", argv, cli_env(tmp_path)).code == 0
    assert (out / MANIFEST_NAME).exists()
    _frames(tmp_path, "mug")
    assert _killed(tmp_path, "exchange", "replace", 3, *argv) == -signal.SIGKILL
    assert not (out / MANIFEST_NAME).exists()
    res = run_cli("export", argv, cli_env(tmp_path))
    assert res.code == 0 and _labels(out) == ["mug", "bowl"]
    assert (out / "theirs.txt").read_text() == "keep me" and (out / MANIFEST_NAME).exists()


@pytest.mark.skipif(not os.path.ismount("/dev/shm"), reason="needs /dev/shm as a mount point")
@pytest.mark.parametrize("extra", [[], ["--overwrite"]])
def test_export_onto_a_mount_point_is_refused_in_one_line(tmp_path, extra):
    frames = _frames(tmp_path, "cup")
    res = run_cli("export", ["export", "vg", frames, "-o", "/dev/shm", *extra],
                  cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 2 and "is a mount point" in res.stderr
    assert "/dev/shm/vg" in res.stderr
