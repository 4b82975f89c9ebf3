"""Ranking a big folder by disagreement runs in a worker process: the window stays usable
(D steps, N says the ranking is on its way), the open frame counts as edited (unsaved), and
the ranking that arrives sorts the Files list and equals the one made in-process."""

from __future__ import annotations

from gui_helpers import key
from PyQt5.QtCore import Qt
from test_files_list_ranks_by_disagreement import labelled, predictions

from labelimg_rel.gui.panels import predictions_ranking
from labelimg_rel.predictions_rank import RankJob, rank_frames


def test_ranking_a_big_folder_runs_in_a_worker_and_counts_the_open_edits(
        make_window, tmp_path, qtbot, monkeypatch):
    monkeypatch.setattr(predictions_ranking, "BACKGROUND_MIN", 0)  # every folder is "big"
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=False)
    labelled(folder, "b.jpg", missing=True, wrong=True)
    labelled(folder, "c.jpg", missing=True, wrong=False)
    window = make_window(folder)
    panel, ranking = window.predictions, window.frame_ranking
    assert panel.load(predictions(tmp_path, ["a.jpg", "b.jpg", "c.jpg"]))
    key(window, Qt.Key_Return)  # a.jpg: the model's missing relation accepted, not saved
    assert window.doc.is_dirty() and panel.rows == []

    key(window, Qt.Key_Down, widget=window.files_panel.order)  # rank by disagreement
    assert panel.ranking.busy and not ranking.ranked
    assert "worker process" in panel.ranking.summary.text()
    assert not panel.rank_button.isEnabled()
    key(window, Qt.Key_D)  # the window is not waiting for it
    assert window.current == "b.jpg"
    key(window, Qt.Key_N)
    assert window.current == "b.jpg"
    assert "Still ranking" in window.statusBar().currentMessage()

    qtbot.waitUntil(lambda: ranking.ranked, timeout=25000)
    assert not panel.ranking.busy and panel.rank_button.isEnabled()
    counts = ranking.counts
    assert counts["a.jpg"] == 0 < counts["c.jpg"] < counts["b.jpg"]  # a.jpg as edited
    assert window.files_panel.visible_names() == ["b.jpg", "c.jpg", "a.jpg"]
    assert "R@50" in panel.ranking.summary.text()
    key(window, Qt.Key_N)  # b.jpg, the top: on to c.jpg (a.jpg agrees now)
    assert window.current == "c.jpg"
    ds = window.dataset
    here = rank_frames(RankJob(ds.image_dir, ds.save_dir, ds.save_format, window.labels,
                               panel.preds.path, None, panel.box_threshold, panel.rel_threshold,
                               list(window.labels.predicates)), panel.preds, ds)
    assert dict(here.counts)["b.jpg"] == counts["b.jpg"]  # a.jpg was saved on the way
    assert here.evaluation.to_json() == panel.ranking.evaluation.to_json()


def test_a_ranking_in_flight_stops_with_new_predictions(make_window, tmp_path, monkeypatch):
    monkeypatch.setattr(predictions_ranking, "BACKGROUND_MIN", 0)
    folder = tmp_path / "images"
    labelled(folder, "a.jpg", missing=True, wrong=True)
    window = make_window(folder)
    panel = window.predictions
    path = predictions(tmp_path, ["a.jpg"])
    panel.load(path)
    panel.rank_button.click()
    worker = panel.ranking._worker
    assert worker is not None and worker.is_alive()
    panel.load(path)  # loaded anew: the old ranking is dropped, its process ended
    assert not panel.ranking.busy and not worker.is_alive()
    assert not window.frame_ranking.ranked
