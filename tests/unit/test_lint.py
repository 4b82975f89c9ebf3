"""The code stays ruff clean (rules in ruff.toml) and type-checks (mypy), gui/ included.

The tools are found beside the running interpreter (a venv's bin/ or Scripts/), then on PATH, so
CI's ``.venv/bin/python -m pytest`` runs them without an activated venv instead of skipping."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def tool(name: str) -> str | None:
    """The ``name`` executable installed with this interpreter, else the one on PATH."""
    here = Path(sys.executable).parent
    for candidate in (here / name, here / f"{name}.exe"):
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    return shutil.which(name)


def _run(name: str, *args: str) -> subprocess.CompletedProcess[str]:
    exe = tool(name)
    if exe is None:
        pytest.skip(f"{name} is installed by the [test] extra")
    return subprocess.run([exe, *args], cwd=ROOT, capture_output=True, text=True)


def test_tools_are_found_beside_the_interpreter(tmp_path, monkeypatch):
    """A venv's tools count even when its bin/ is not on PATH (CI runs no activate)."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "ruff"
    fake.write_text("#!/bin/sh\n")
    fake.chmod(0o755)
    monkeypatch.setattr(sys, "executable", str(bin_dir / "python"))
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    assert tool("ruff") == str(fake)
    assert tool("no-such-tool") is None


def test_ruff_clean():
    result = _run("ruff", "check", ".")
    assert result.returncode == 0, result.stdout + result.stderr


# Being refactored on branches s1/s2/p25: their owners make these type-check as they move them,
# and the lead empties this list after merging. Every other module, gui/ included, is checked.
NOT_YET_TYPED = [
]


def test_package_type_checks():
    """The core and the GUI type-check (PyQt5's own stubs for Qt), so each API says what it
    takes, and a misspelt Qt enum or a None Qt can return is found before a user meets it."""
    excludes = [arg for path in NOT_YET_TYPED
                for arg in ("--exclude", f"^labelimg_rel/{re.escape(path)}$")]
    result = _run("mypy", "--ignore-missing-imports", "--follow-imports=silent", *excludes,
                  "labelimg_rel")
    assert result.returncode == 0, result.stdout + result.stderr
