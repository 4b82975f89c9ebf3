"""CI runs exactly the README's test command, inside an outer timeout (a backstop for a hang
that the per-test limit cannot interrupt), and the per-test limit lets the run go on."""

from __future__ import annotations

import configparser
import re
import shlex
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def readme_test_command() -> str:
    first = re.search(r"```bash\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"),
                      flags=re.S)
    assert first is not None
    lines = [ln for ln in first.group(1).splitlines() if "# run the tests" in ln]
    assert len(lines) == 1, lines
    return lines[0].split("#", 1)[0].strip()


def test_ci_runs_the_readme_test_command_inside_a_timeout():
    command = readme_test_command()
    assert command.startswith("python -m pytest ") and command.endswith(" tests")
    ci = [ln.strip() for ln in (ROOT / ".ci" / "run").read_text().splitlines()
          if "pytest" in ln and not ln.lstrip().startswith("#")
          and "pip install" not in ln]
    assert len(ci) == 1, ci
    words = shlex.split(ci[0])
    assert words[0] == "timeout", ci[0]
    rest = [w for w in words[1:] if not w.startswith("-")]
    limit = rest[0]
    assert re.fullmatch(r"\d+[smh]?", limit), limit
    assert ci[0].endswith(command), (ci[0], command)
    assert "--durations" in command  # the slowest tests are printed


def test_a_test_over_the_limit_fails_alone_and_the_run_goes_on(tmp_path):
    """With the project's pytest.ini, a hung test fails by itself and the later tests still run
    and are summed up (the thread method ended the whole run with no summary)."""
    (tmp_path / "test_hang.py").write_text(textwrap.dedent("""
        import time

        def test_hangs():
            time.sleep(60)

        def test_after_the_hang():
            pass
    """))
    run = subprocess.run([sys.executable, "-m", "pytest", "-c", str(ROOT / "pytest.ini"),
                          "--rootdir", str(tmp_path), "-p", "no:cacheprovider", "-q",
                          "--timeout", "2", str(tmp_path / "test_hang.py")],
                         capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert "1 failed, 1 passed" in run.stdout, run.stdout[-2000:] + run.stderr[-2000:]
    assert "Timeout" in run.stdout
    ini = configparser.ConfigParser()
    ini.read(ROOT / "pytest.ini")
    assert 60 <= int(ini["pytest"]["timeout"]) <= 300  # far above a normal test's 30 s
