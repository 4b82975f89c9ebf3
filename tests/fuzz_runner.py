"""Run one CLI command in its own process and judge it as the fuzz campaigns do (issue 22's
families in tests/unit/test_fuzz_*.py and tools/fuzz_round2.py share this).

A run is good when it exits 0, 1 or 2 within its timeout, prints no traceback and no Python
warning, and an exit 2 ends with one ``labelimg-rel:`` line.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

TIMEOUT_S = 25


@dataclass
class CliResult:
    name: str
    argv: list[str]
    code: int | None  # None: killed at the timeout (a hang)
    stdout: str
    stderr: str
    seconds: float


def cli_env(tmp: Path, **extra: str) -> dict[str, str]:
    """Warnings shown, settings and data in ``tmp``, no display."""
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", XDG_DATA_HOME=str(tmp / "xdg"),
               XDG_CONFIG_HOME=str(tmp / "xdg-config"), HOME=str(tmp / "home"),
               PYTHONWARNINGS="default", **extra)
    env.pop("PYTHONSTARTUP", None)
    return env


def run_cli(name: str, argv: list[object], env: dict[str, str], timeout: float = TIMEOUT_S,
            preexec: Callable[[], None] | None = None) -> CliResult:
    args = [os.fsdecode(a) if isinstance(a, bytes) else str(a) for a in argv]
    start = time.monotonic()
    try:
        proc = subprocess.run([sys.executable, "-m", "labelimg_rel", *args], env=env,
                              capture_output=True, text=True, errors="replace",
                              timeout=timeout, stdin=subprocess.DEVNULL, preexec_fn=preexec)
    except subprocess.TimeoutExpired:
        return CliResult(name, args, None, "", "timeout", time.monotonic() - start)
    return CliResult(name, args, proc.returncode, proc.stdout, proc.stderr,
                     time.monotonic() - start)


def problems(res: CliResult) -> list[str]:
    """Everything wrong with one run, as short lines (empty when it behaved)."""
    name, errs = res.name, []
    if res.code is None:
        return [f"{name}: hang (no exit within the timeout)"]
    if res.code not in (0, 1, 2):
        errs.append(f"{name}: exit {res.code} (abort or crash)")
    if "Traceback" in res.stderr or "Traceback" in res.stdout:
        errs.append(f"{name}: traceback: {res.stderr.strip().splitlines()[-1:]}")
    if "Warning:" in res.stderr or "leaked semaphore" in res.stderr:
        errs.append(f"{name}: Python warning on stderr: "
                    f"{[ln for ln in res.stderr.splitlines() if 'Warning' in ln][:1]}")
    if res.code == 2:
        lines = res.stderr.strip().splitlines()
        if not lines or not lines[-1].startswith("labelimg-rel:"):
            errs.append(f"{name}: exit 2 without a final 'labelimg-rel:' line: {lines[-1:]}")
    return errs
