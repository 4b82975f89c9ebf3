"""The frame-ranking model the Predictions dock fills and the Files list and N read (no window):
most disagreement first with ties in the given order, N's next frame wraps and skips frames that
agree, the ranking only rules while predictions are loaded, and every change is observed."""

from __future__ import annotations

from labelimg_rel.predictions_rank import FrameRanking


def test_ranking_orders_most_first_and_n_wraps_past_frames_that_agree():
    ranking = FrameRanking()
    seen = []
    ranking.observers.append(lambda: seen.append((ranking.active, list(ranking.order))))
    ranking.set_available(True)
    ranking.set_counts([("a", 1), ("b", 3), ("c", 0), ("d", 1)])
    assert ranking.order == ["b", "a", "d", "c"]  # a before d: the given order breaks ties
    assert [ranking.rank_of(n) for n in "abcdx"] == [1, 0, 3, 2, None]
    assert ranking.next_after("b") == "a"
    assert ranking.next_after("d") == "b"  # the last that disagrees: around to the top
    assert ranking.next_after("c") == "b"  # a frame that agrees: from the top
    assert ranking.next_after(None) == "b"
    ranking.set_counts([("a", 2), ("c", 0)])
    assert ranking.next_after("a") is None  # no other frame disagrees
    assert len(seen) == 3


def test_ranking_rules_only_while_predictions_are_loaded():
    ranking = FrameRanking()
    ranking.set_active(True)
    assert not ranking.active  # nothing loaded: the choice cannot be made
    ranking.set_available(True)
    ranking.set_counts([("a", 1)])
    ranking.set_active(True)
    assert ranking.active and ranking.ranked
    ranking.set_available(False)  # another folder, or the predictions dropped
    assert not ranking.active and not ranking.ranked and ranking.rank_of("a") is None
