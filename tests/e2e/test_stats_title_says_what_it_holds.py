"""The Statistics dialog's title says what it holds and of which folders: it read "Dataset
Statistics — images" (the image folder's last part, what most datasets call it) and said
nothing of the model recall it showed once predictions were scored."""

from __future__ import annotations

import os

from gui_helpers import key
from PyQt5.QtCore import Qt
from test_files_list_ranks_by_disagreement import labelled, predictions


def stats_title(window, qtbot) -> str:
    key(window, Qt.Key_I, Qt.ControlModifier)  # View → Dataset Statistics…
    dlg = window.stats_dialog
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not None, timeout=20000)
    return dlg.windowTitle()


def test_stats_title_says_what_it_holds(make_window, tmp_path, qtbot):
    folder = tmp_path / "robot_day" / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)
    labelled(folder, "b.jpg", missing=False, wrong=False)
    window = make_window(folder)
    title = stats_title(window, qtbot)
    assert title == "Dataset Statistics — labels of robot_day/images"
    assert window.predictions.load(predictions(tmp_path, ["a.jpg", "b.jpg"]))
    window.predictions.rank_button.click()  # scored: the dialog shows the model's recall too
    assert window.predictions.ranking.evaluation is not None
    window.stats_dialog.refresh_button.click()
    qtbot.waitUntil(lambda: window.stats_dialog.reading is None, timeout=20000)
    assert any(c.section.key == "recall_all" for c in window.stats_dialog.charts)
    assert window.stats_dialog.windowTitle() == \
        "Dataset Statistics — labels and the model's recall@50 of robot_day/images"


def test_stats_title_names_a_separate_label_folder(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = "/".join(os.path.normpath(demo_data["images"]).split(os.sep)[-2:])
    labels = "/".join(os.path.normpath(demo_data["labels"]).split(os.sep)[-2:])
    assert stats_title(window, qtbot) == \
        f"Dataset Statistics — labels of {images} (labels in {labels})"
