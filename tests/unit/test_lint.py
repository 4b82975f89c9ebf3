"""The code stays ruff clean (rules in ruff.toml) and the core type-checks (mypy).

The tools are found beside the running interpreter (a venv's bin/ or Scripts/), then on PATH, so
CI's ``.venv/bin/python -m pytest`` runs them without an activated venv instead of skipping."""

import os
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


def test_core_type_checks():
    """The Qt-free core (everything but gui/) type-checks, so its API says what it takes."""
    result = _run("mypy", "--ignore-missing-imports", "--follow-imports=silent", "--exclude",
                  "labelimg_rel/gui/", "labelimg_rel")
    assert result.returncode == 0, result.stdout + result.stderr
