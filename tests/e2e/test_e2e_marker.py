"""Tests under tests/e2e/ carry the e2e marker and can import the shared GUI helpers."""

import pytest


def test_e2e_tests_carry_the_e2e_marker_and_see_the_helpers(request: pytest.FixtureRequest) -> None:
    import gui_helpers

    assert request.node.get_closest_marker("e2e") is not None
    assert hasattr(gui_helpers, "__file__")
