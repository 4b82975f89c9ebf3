"""The code stays ruff clean (rules in ruff.toml) and the core type-checks (mypy)."""

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.skipif(shutil.which("ruff") is None, reason="ruff is installed by the [test] extra")
def test_ruff_clean():
    result = subprocess.run(["ruff", "check", "."], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.skipif(shutil.which("mypy") is None, reason="mypy is installed by the [test] extra")
def test_core_type_checks():
    """The Qt-free core (everything but gui/) type-checks, so its API says what it takes."""
    result = subprocess.run(["mypy", "--ignore-missing-imports", "--follow-imports=silent",
                             "--exclude", "labelimg_rel/gui/", "labelimg_rel"], cwd=ROOT,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
