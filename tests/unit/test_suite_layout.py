"""The suite's two halves are marked so either runs alone."""

import pytest


def test_unit_tests_carry_the_unit_marker(request: pytest.FixtureRequest) -> None:
    assert request.node.get_closest_marker("unit") is not None
    assert request.node.get_closest_marker("e2e") is None


def test_every_test_file_lives_in_unit_or_e2e() -> None:
    """A reader finds a test by its half: no test module sits loose in tests/."""
    from pathlib import Path

    loose = sorted(p.name for p in Path(__file__).resolve().parents[1].glob("test_*.py"))
    assert not loose, f"move these into tests/unit/ or tests/e2e/: {loose}"
