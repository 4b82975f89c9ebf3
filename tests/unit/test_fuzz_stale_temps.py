"""Issue 22, item 17: a command that has nothing to write still removes our own temp files that
a killed write left (older than a minute, our naming only) from the folders it works on; a
young one (a write in progress) and a foreign look-alike stay."""

from __future__ import annotations

import os
import time

import pytest
from fuzz_corpus import png_bytes, stale_temps, vg_import_folder, voc
from fuzz_runner import cli_env, problems, run_cli


def _frames(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    (folder / "a.png").write_bytes(png_bytes())
    (folder / "a.xml").write_text(voc(), encoding="utf-8")
    return folder


@pytest.mark.parametrize("command", [["check"], ["stats"], ["suggest"],
                                     ["propagate", "--dry-run"]])
def test_commands_with_nothing_to_write_sweep_stale_temps(tmp_path, command):
    folder = _frames(tmp_path)
    temps = stale_temps(folder)
    res = run_cli(command[0], [command[0], folder, *command[1:]], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert not temps["stale"].exists()
    assert temps["young"].exists() and temps["foreign"].exists()


def test_import_and_export_sweep_their_output_folders(tmp_path):
    out = tmp_path / "labels"
    temps = stale_temps(out)
    partial = tmp_path / ".labels.partial-abc123"  # a killed import's hidden sibling
    partial.mkdir()
    (partial / "x.xml").write_text(voc(), encoding="utf-8")
    old = time.time() - 120
    os.utime(partial, (old, old))
    res = run_cli("import", ["import", "vg", vg_import_folder(tmp_path), "-o", out,
                             "--overwrite"], cli_env(tmp_path))
    assert res.code == 0, res.stderr
    assert not temps["stale"].exists() and temps["young"].exists()
    assert not partial.exists()
    vg = tmp_path / "vg"
    stale_export = tmp_path / ".vg.partial-zzz999"
    stale_export.mkdir()
    (stale_export / "objects.json").write_text("[]", encoding="utf-8")
    os.utime(stale_export, (old, old))
    refused = run_cli("export", ["export", "vg", _frames(tmp_path), "-o", out],
                      cli_env(tmp_path))
    assert refused.code == 2  # refused (not an export folder) ...
    res = run_cli("export", ["export", "vg", tmp_path / "frames", "-o", vg], cli_env(tmp_path))
    assert res.code == 0 and not stale_export.exists()  # ... the next one sweeps first
