"""Frames ranked by how much model and labels disagree, and the model's SGB figures on them
(shown in the Predictions dock and the Statistics view).

A ranking keeps every frame's disagreement scores (``predictions_rank_scores``), so when a
threshold slider settles the frames are counted and ranked anew at once, in place (a few
milliseconds for 10,000 frames), without reading a file or starting a worker again."""

from __future__ import annotations

import copy
import multiprocessing
from collections.abc import Callable
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import Protocol

from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtWidgets import QApplication, QLabel, QListWidget, QListWidgetItem, QPushButton

from ...dataset import Dataset
from ...model import LabelSet
from ...predictions import PredictionSet
from ...predictions_rank import FrameRanking, RankJob, RankResult, rank_frames, rank_in_worker
from ...predictions_rank_scores import RankScores
from ...sgg_eval import Evaluation
from ..document import AnnotationDocument
from ..reporting import Reporter

BACKGROUND_MIN = 300  # frames: a smaller folder is ranked at once, here
SETTLE_MS = 250  # a slider still for this long has settled: the frames are ranked anew


class RankingSource(Protocol):
    """What the ranking reads of the Predictions dock it belongs to."""

    preds: PredictionSet | None
    companion: str | None  # the file read beside the predictions (SGB info, COCO file)
    rank_button: QPushButton
    doc: AnnotationDocument
    labels: LabelSet
    dataset: Callable[[], Dataset | None]
    report: Reporter

    @property
    def box_threshold(self) -> float: ...

    @property
    def rel_threshold(self) -> float: ...


def headline(ev: Evaluation) -> str:
    """R@50 / mR@50 overall, for the robot and for the rest, with what was left out."""
    def pct(v: float | None) -> str:
        return "-" if v is None else f"{100 * v:.1f}%"

    parts = []
    for subset, title in (("all", "all"), ("robot", "robot"), ("other", "other")):
        f = ev.figures(subset)
        parts.append(f"{title}: R@50 {pct(f.recall['gc'][50])}, mR@50 "
                     f"{pct(f.mean_recall['gc'][50])}")
    return (f"{ev.mode} on {len(ev.results)} of {ev.labelled} labelled frames "
            f"({ev.no_labelled_relations} without labelled, {ev.no_predicted_relations} without "
            f"predicted relations left out) — " + "; ".join(parts))


class Ranking:
    """The dock's ranking section: scores the model on the labelled frames, fills the
    frame-ranking model (which the Files list and N read) and lists the frames."""

    def __init__(self, panel: RankingSource, model: FrameRanking,
                 open_image: Callable[[str], object]) -> None:
        self.panel, self.model, self.open_image = panel, model, open_image
        self.order: list[tuple[str, int]] = []  # (frame, disagreements), most first
        self.evaluation: Evaluation | None = None
        self.scores: RankScores | None = None  # the ranked frames' counts at any thresholds
        self.unreadable = 0
        self.thresholds: tuple[float, float] | None = None  # (box, relation) counted at
        self.summary = QLabel("")
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.list = QListWidget()
        self.list.hide()  # until frames are ranked
        self.list.itemClicked.connect(self._clicked)
        self._worker: BaseProcess | None = None
        self._receive: Connection | None = None
        self._poll = QTimer(self.summary)
        self._poll.setInterval(100)
        self._poll.timeout.connect(self._check)
        self._settle = QTimer(self.summary)
        self._settle.setSingleShot(True)
        self._settle.setInterval(SETTLE_MS)
        self._settle.timeout.connect(self.follow_thresholds)

    def _clicked(self, item: QListWidgetItem) -> None:
        row = self.list.row(item)
        if 0 <= row < len(self.order):
            self.open_image(self.order[row][0])

    def thresholds_moved(self) -> None:
        """A slider moved: rank anew once it has settled (each move restarts the wait)."""
        if self.scores is not None:
            self._settle.start()

    def follow_thresholds(self) -> None:
        """Count and rank the frames at the dock's thresholds now (if they changed)."""
        self._settle.stop()
        if self.scores is None or self.evaluation is None:
            return
        now = (self.panel.box_threshold, self.panel.rel_threshold)
        if now != self.thresholds:
            self._fill(self.scores.counts(*now), now)

    def clear(self) -> None:
        self.stop()
        self._settle.stop()
        self.order, self.evaluation, self.scores, self.thresholds = [], None, None, None
        self.model.clear()
        self.summary.setText("")
        self.list.clear()
        self.list.hide()

    @property
    def busy(self) -> bool:
        return self._worker is not None

    def run(self) -> None:
        """Rank every labelled frame the predictions name (the open one as edited): here for
        a small folder, else in a worker process while the window stays usable."""
        panel = self.panel
        preds, dataset, doc = panel.preds, panel.dataset(), panel.doc
        if preds is None or dataset is None or self.busy:
            return
        job = RankJob(dataset.image_dir, dataset.save_dir, dataset.save_format,
                      copy.deepcopy(panel.labels), preds.path, panel.companion,
                      panel.box_threshold, panel.rel_threshold, list(panel.labels.predicates),
                      (doc.name, doc.ann.copy()) if doc.name and doc.ann is not None else None)
        if len(dataset.images) < BACKGROUND_MIN:
            QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
            try:
                self._show(rank_frames(job, preds, dataset))
            finally:
                QApplication.restoreOverrideCursor()
            return
        context = multiprocessing.get_context("spawn")
        receive, send = context.Pipe(duplex=False)
        worker = context.Process(target=rank_in_worker, args=(job, send), daemon=True)
        try:
            worker.start()
        except OSError as exc:  # no process to be had: rank here, the window waits
            receive.close()
            panel.report.message(f"Ranking here (no worker process: {exc})", 4000)
            self._show(rank_frames(job, preds, dataset))
            return
        send.close()
        self._worker, self._receive = worker, receive
        self._poll.start()
        self.summary.setText(f"Ranking frames by disagreement… (reading "
                             f"{len(dataset.images)} frames in a worker process; the window "
                             "stays usable)")
        panel.rank_button.setEnabled(False)

    def stop(self) -> None:
        """Drop a ranking in flight (new predictions, another folder, the window closing)."""
        worker, receive = self._worker, self._receive
        self._worker = self._receive = None
        self._poll.stop()
        if worker is not None and receive is not None:
            receive.close()
            worker.terminate()
            worker.join(5)
        self.panel.rank_button.setEnabled(True)

    def _check(self) -> None:
        worker, receive = self._worker, self._receive
        if worker is None or receive is None:
            return
        try:
            ready = receive.poll()
            result = receive.recv() if ready else None
        except (EOFError, OSError):
            ready, result = True, "the worker process ended without a result"
        if not ready:
            if not worker.is_alive():
                ready, result = True, "the worker process ended without a result"
            else:
                return
        self.stop()
        if isinstance(result, RankResult):
            self._show(result)
        else:
            self.summary.setText(f"Ranking failed: {result}")

    def _show(self, result: RankResult) -> None:
        """A new ranking, counted at the sliders' values now (they may have moved since the
        ranking started)."""
        self.evaluation, self.scores, self.unreadable = \
            result.evaluation, result.scores, result.unreadable
        self.thresholds = None
        self.follow_thresholds()

    def _fill(self, counts: list[tuple[str, int]], at: tuple[float, float]) -> None:
        assert self.evaluation is not None
        self.thresholds = at
        self.order = sorted(counts, key=lambda c: -c[1])
        self.list.clear()
        self.list.addItems([f"{n:4d}  {name}" for name, n in self.order])  # one call for all
        self.list.show()
        box, rel = at
        self.summary.setText(headline(self.evaluation)
                             + f"; disagreements at boxes ≥ {box:.2f}, relations ≥ {rel:.2f}"
                             + (f"; {self.unreadable} unreadable file(s) skipped"
                                if self.unreadable else ""))
        self.model.set_counts(counts)

    def next_frame(self) -> None:
        """N with ranking on: the next frame down the list (from the top after the last)."""
        if self._settle.isActive():  # a slider just moved: N goes down the new ranking
            self.follow_thresholds()
        if not self.model.ranked and not self.busy:
            self.run()
        if self.busy:
            self.panel.report.message("Still ranking frames by disagreement: N follows the ranking "
                              "when it is ready", 4000)
            return
        if not any(self.model.counts.values()):
            self.panel.report.message("No frame disagrees with the predictions", 4000)
            return
        target = self.model.next_after(self.panel.doc.name or None)
        if target is None:
            self.panel.report.message("No other frame disagrees with the predictions", 4000)
            return
        self.open_image(target)
