"""The eval benchmark runs end to end at a tiny size (its figures are not checked here)."""

import json
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_eval.py"


def test_eval_benchmark_runs(tmp_path):
    out = subprocess.run([sys.executable, str(BENCH), "--images", "6", "--rels", "10",
                          "--no-gui", "--dir", str(tmp_path)], capture_output=True, text=True,
                         check=True, timeout=120).stdout
    got = json.loads(out)
    assert got["images_scored"] == 6 and got["exit"] == 0 and "loadavg_1m" in got
