"""The benchmark scripts run end to end at a tiny size (their figures are not checked here)."""

import json
import subprocess
import sys
from pathlib import Path

BENCH = Path(__file__).resolve().parents[2] / "benchmarks"


def test_pose_benchmark_runs(tmp_path):
    out = subprocess.run([sys.executable, str(BENCH / "bench_poses.py"), "--rows", "2000",
                          "--images", "300", "--dir", str(tmp_path)],
                         capture_output=True, text=True, check=True).stdout
    got = json.loads(out)
    assert got["rows"] == 2000 and got["matched"] == 300 and "load_avg_1m" in got
    for layout in ("rostopic", "tum", "plain"):  # ours beside the libraries, per layout
        assert {"ours", "ours_streaming", "pandas_c", "pyarrow", "loadtxt"} <= set(got[layout])


def test_export_benchmark_runs(tmp_path):
    out = subprocess.run([sys.executable, str(BENCH / "bench_export.py"), "--sizes", "20,30",
                          "--repeat", "1", "--dir", str(tmp_path)], capture_output=True,
                         text=True, check=True).stdout
    lines = [json.loads(line) for line in out.splitlines()]
    assert [g["images"] for g in lines] == [20, 30]  # one line per size
    for got in lines:
        assert "vg_to_parse_ratio" in got and "load_avg_1m_before_after" in got
        assert sum(got["mix"].values()) == got["images"]


def test_suggest_benchmark_runs(tmp_path):
    out = subprocess.run([sys.executable, str(BENCH / "bench_suggest.py"), "--frames", "4",
                          "--dir", str(tmp_path)], capture_output=True, text=True,
                         check=True).stdout
    assert '"relations": 48' in out


def test_gui_benchmark_runs(tmp_path):
    """A smoke run only (2 switches of each kind, one startup): the figures are measured by
    running the benchmark at its defaults, not here."""
    out = subprocess.run([sys.executable, str(BENCH / "bench_gui.py"), "--images", "12",
                          "--dir", str(tmp_path), "--no-labelimg", "--hold-seconds", "0.2",
                          "--startup-runs", "1", "--switches", "2", "--dense-boxes", "3"],
                         capture_output=True, text=True, check=True,
                         timeout=90).stdout  # under pytest.ini's 120 s
    assert '"images": 12' in out and '"frames": "photo"' in out and "paint_ms" in out
    for figure in ("cold_switch_ms", "cold_switch_sharp_ms", "jump_sharp_ms", "held_key",
                   "held_worst_ms", "startup_s", "loadavg_end"):
        assert figure in out
    dense = json.loads(out)["dense"]
    assert dense[0]["boxes"] == 3 and dense[0]["relations"] == 6
    assert all(dense[0][f"{k}_ms"] > 0 for k in ("G", "Enter", "undo", "redo", "delete"))


def test_relations_benchmark_runs():
    out = subprocess.run([sys.executable, str(BENCH / "bench_relations.py"), "--boxes", "12"],
                         capture_output=True, text=True, check=True).stdout
    assert '"relations": 132' in out and "review_s" in out
