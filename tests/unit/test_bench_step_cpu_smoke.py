"""benchmarks/bench_step_cpu.py runs end to end at a tiny size (its figures are not checked)."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BENCH = ROOT / "benchmarks" / "bench_step_cpu.py"


def test_step_cpu_benchmark_runs(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, str(BENCH), "--images", "12", "--keys", "3",
                          "--profile", "5", "--hold-seconds", "0.2", "--dir", str(tmp_path)],
                         env=env, capture_output=True, text=True, timeout=120, check=True).stdout
    figures = json.loads(out.splitlines()[0])
    assert figures["keys"] == 3 and figures["images"] == 12
    assert {"cpu_median_ms", "cpu_min_ms", "wall_median_ms", "loadavg"} <= figures.keys()
    assert {"worst_ms", "gui_cpu_per_key_ms", "process_cpu_per_key_ms"} <= figures["held"].keys()
    assert "cumulative" in out  # the profile follows the figures
