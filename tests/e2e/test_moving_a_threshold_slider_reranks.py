"""With the Files list ranked by disagreement, moving a threshold slider in the Predictions dock
re-ranks the frames by themselves once the slider settles: the counts, the Files list's order,
the dock's list and N all follow the new threshold, without reading the frames again; the
first ranking is made where the sliders stand when it is asked for."""

from __future__ import annotations

from gui_helpers import key
from PyQt5.QtCore import Qt
from test_files_list_ranks_by_disagreement import labelled, predictions

from labelimg_rel.gui.panels import predictions_ranking


def test_moving_a_threshold_slider_reranks_the_files_list(make_window, tmp_path, qtbot,
                                                          monkeypatch):
    folder = tmp_path / "images"
    # At relations >= 0.20: b 3 (two triples the labels lack, one wrong), a 1, c 0.
    # At >= 0.75: a's missing triple (0.70) drops out, c's labelled "right of" (0.70) is low.
    labelled(folder, "a.jpg", missing=True, wrong=False)
    labelled(folder, "b.jpg", missing=True, wrong=True)
    labelled(folder, "c.jpg", missing=False, wrong=False)
    window = make_window(folder)
    files, panel, ranking = window.files_panel, window.predictions, window.frame_ranking
    rankings = []
    real = predictions_ranking.rank_frames
    monkeypatch.setattr(predictions_ranking, "rank_frames",
                        lambda *a: rankings.append(1) or real(*a))
    assert panel.load(predictions(tmp_path, ["a.jpg", "b.jpg", "c.jpg"]))
    key(window, Qt.Key_Down, widget=files.order)  # "Most disagreement first"
    assert ranking.active and rankings == [1]
    assert files.visible_names() == ["b.jpg", "a.jpg", "c.jpg"]
    assert (ranking.counts["b.jpg"], ranking.counts["a.jpg"], ranking.counts["c.jpg"]) == \
        (3, 1, 0)

    slider = panel.rel_slider
    assert slider.value() == 20
    slider.setFocus()
    for _ in range(55):  # the arrow keys, one step each: 0.20 -> 0.75
        qtbot.keyClick(slider, Qt.Key_Right)
    assert slider.value() == 75 and panel.rel_value.text() == "0.75"
    qtbot.waitUntil(lambda: files.visible_names() == ["b.jpg", "c.jpg", "a.jpg"], timeout=5000)
    assert (ranking.counts["b.jpg"], ranking.counts["c.jpg"], ranking.counts["a.jpg"]) == \
        (2, 1, 0)
    assert rankings == [1]  # counted anew from the ranking's scores, nothing read again
    dock_rows = [panel.ranking.list.item(r).text() for r in range(panel.ranking.list.count())]
    assert [row.split()[-1] for row in dock_rows] == ["b.jpg", "c.jpg", "a.jpg"]
    assert "relations ≥ 0.75" in panel.ranking.summary.text()
    assert window.current == "a.jpg"
    key(window, Qt.Key_N)  # down the new ranking: a.jpg agrees now, so to b.jpg then c.jpg
    assert window.current == "b.jpg"
    key(window, Qt.Key_N)
    assert window.current == "c.jpg"

    for _ in range(55):  # and back: the first order again
        qtbot.keyClick(slider, Qt.Key_Left)
    qtbot.waitUntil(lambda: files.visible_names() == ["b.jpg", "a.jpg", "c.jpg"], timeout=5000)
    assert ranking.counts["a.jpg"] == 1 and rankings == [1]
