"""The perf regression guard: each figure (export, pose parsing, save, eval) is timed beside a
bare baseline of the same work in the same run (the bare parse, the library alone, the bare
write + fsync + rename, the bare json.loads), and fails when their ratio is more than 3x the
ratio recorded in benchmarks/perf_baselines.json. A slow or loaded machine slows both sides, so
it does not fail the guard; a figure that got 3x slower against its floor does."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import perf_guard

BASELINES = perf_guard.recorded()


@pytest.mark.parametrize("name", perf_guard.NAMES)
def test_figure_stays_within_3x_of_its_recorded_ratio_to_the_bare_baseline(tmp_path, name):
    assert name in BASELINES, f"{name}: no recorded ratio (run perf_guard.py --record)"
    got = perf_guard.measure(name, str(tmp_path))
    if got is None:
        pytest.skip(f"{name}: its library is not installed")
    problem = perf_guard.verdict(name, got, BASELINES)
    assert problem is None, problem


def test_the_guard_fails_a_figure_slowed_past_3x(tmp_path):
    """The streaming pose reader burdened with five more runs of its own baseline per load
    (a ratio 5 higher: past 3x the recorded one) is failed."""
    got = perf_guard.measure("poses_stream", str(tmp_path), burden=5, repeat=3)
    assert got is not None
    assert perf_guard.verdict("poses_stream", got, BASELINES) is not None
