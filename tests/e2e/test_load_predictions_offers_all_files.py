"""File → Load Predictions… offers "All files (*)" beside "Predictions (*.json)": a model's
output saved as ``.out`` or without an extension is picked from the same dialog and loaded."""

from __future__ import annotations

import shutil
from pathlib import Path

from gui_helpers import Answers
from PyQt5.QtWidgets import QApplication, QFileDialog
from test_files_list_ranks_by_disagreement import labelled, predictions


def test_load_predictions_offers_all_files(make_window, tmp_path, qtbot):
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)
    window = make_window(folder)
    output = tmp_path / "model_output"  # no .json: only "All files (*)" lists it
    shutil.move(predictions(tmp_path, ["a.jpg"]), output)
    filters: list[list[str]] = []

    def look() -> None:
        dlg = QApplication.activeModalWidget()
        assert isinstance(dlg, QFileDialog)
        filters.append(dlg.nameFilters())
        dlg.selectNameFilter("All files (*)")
        filters.append([dlg.selectedNameFilter()])

    answers = Answers(look, Path(output))
    window.predictions.load_action.trigger()  # File → Load Predictions…
    qtbot.waitUntil(lambda: answers.done)
    assert filters == [["Predictions (*.json)", "All files (*)"], ["All files (*)"]]
    assert answers.seen == [("Load predictions", str(output))]
    assert window.predictions.preds is not None
    assert window.predictions.source.text().startswith("model_output:")
