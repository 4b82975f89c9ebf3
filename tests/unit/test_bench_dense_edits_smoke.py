"""benchmarks/bench_dense_edits.py runs end to end at a tiny size (its figures are not checked)."""

import json
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks" / "bench_dense_edits.py"


def test_dense_edit_benchmark_runs():
    out = subprocess.run([sys.executable, str(BENCH), "--boxes", "4", "--repeat", "1"],
                         capture_output=True, text=True, timeout=90, check=True).stdout
    figures = json.loads(out)
    for run in ("boxes_4", "boxes_4_matrix"):
        assert figures[run]["relations"] == 12
        for edit in ("g", "enter", "undo", "redo", "delete", "undo_delete"):
            assert {"key_ms", "frame_ms", "key_cpu_ms"} <= figures[run][edit].keys()
    assert "load_avg_1m_before" in figures
