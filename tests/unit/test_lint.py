"""The code stays ruff clean (rules in ruff.toml) and type-checks (mypy), gui/ included.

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


# mypy in layers sharing one cache, each a test of its own: a cold check of the whole package
# took over 30 s on a loaded machine, and each layer reuses what the one before it analysed.
# They run in this order on one worker (the suite distributes whole files).
LAYERS = {
    "formats": ["labelimg_rel/formats"],
    "core": ["--exclude", "^labelimg_rel/(gui|cli)/", "labelimg_rel"],
    "cli": ["labelimg_rel/cli"],
    "gui": ["labelimg_rel"],  # the last layer checks everything: nothing is left out
}


@pytest.fixture(scope="module")
def mypy_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("mypy_cache")


@pytest.mark.parametrize("layer", list(LAYERS))
def test_package_type_checks(layer: str, mypy_cache: Path) -> None:
    """The core and the GUI type-check (PyQt5's own stubs for Qt), so each API says what it
    takes, and a misspelt Qt enum or a None Qt can return is found before a user meets it."""
    result = _run("mypy", "--ignore-missing-imports", "--follow-imports=silent",
                  "--cache-dir", str(mypy_cache), *LAYERS[layer])
    assert result.returncode == 0, result.stdout + result.stderr
