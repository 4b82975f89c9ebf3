"""benchmarks/bench_saves.py runs end to end at a tiny size (its figures are not checked)."""

import json
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_saves.py"


def test_save_benchmark_runs():
    out = subprocess.run([sys.executable, str(BENCH), "--files", "5", "--boxes", "3"],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    figures = json.loads(out)
    assert figures["files"] == 5 and "save_with_history_ms_per_file" in figures
