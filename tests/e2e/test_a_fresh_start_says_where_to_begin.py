"""The window opened with no folder says where to begin (Ctrl+U, --demo, F1) instead of a
blank canvas and "No folder open"; and the Predicates dock's buttons wait for a picked pair
(they were live before any image, and did nothing)."""

from labelimg_rel.gui.app import START_HINT, create_window


def test_a_fresh_start_says_where_to_begin(qtbot, isolated_settings):
    window = create_window(show=True)
    qtbot.addWidget(window)
    assert window.dataset is None
    assert window.statusBar().currentMessage() == START_HINT
    assert "Ctrl+U" in START_HINT and "--demo" in START_HINT and "F1" in START_HINT
    panel = window.relations_panel
    assert panel.predicate_buttons
    assert not any(b.isEnabled() for b in [*panel.predicate_buttons, panel.create_button])


def test_predicate_buttons_wait_for_a_pair(make_window, demo_data):
    from gui_helpers import click
    from snapshot_scenes import _clear_spot

    window = make_window(demo_data["images"], demo_data["labels"])
    panel = window.relations_panel
    assert not any(b.isEnabled() for b in panel.predicate_buttons)
    panel.set_predicates([*window.labels.predicates, "on"])  # a predicate added mid-session
    assert not any(b.isEnabled() for b in panel.predicate_buttons)
    click(window, *_clear_spot(window, 1))  # subject
    click(window, *_clear_spot(window, 3))  # object: a pair picked
    assert "→" in panel.pair_label.text()
    assert all(b.isEnabled() for b in panel.predicate_buttons)  # the new one too
