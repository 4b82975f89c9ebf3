"""Frames ranked by how much model and labels disagree, and the model's SGB figures on them
(shown in the Predictions dock and the Statistics view)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication, QLabel, QListWidget, QListWidgetItem

from ...dataset import Dataset
from ...effector import DEFAULT_ROBOT_LABEL
from ...errors import AnnotationFileError
from ...model import ImageAnnotation, LabelSet
from ...prediction_review import disagreements
from ...predictions import PredictionSet
from ...predictions_rank import FrameRanking
from ...sgg_eval import Evaluation, evaluate
from ..document import AnnotationDocument


class RankingSource(Protocol):
    """What the ranking reads of the Predictions dock it belongs to."""

    preds: PredictionSet | None
    doc: AnnotationDocument
    labels: LabelSet
    dataset: Callable[[], Dataset | None]
    status: Callable[[str, int], None]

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
        self.summary = QLabel("")
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.list = QListWidget()
        self.list.hide()  # until frames are ranked
        self.list.itemClicked.connect(self._clicked)

    def _clicked(self, item: QListWidgetItem) -> None:
        self.open_image(item.data(Qt.ItemDataRole.UserRole))

    def clear(self) -> None:
        self.order, self.evaluation = [], None
        self.model.clear()
        self.summary.setText("")
        self.list.clear()
        self.list.hide()

    def run(self) -> None:
        """Read every labelled frame the predictions name (the open one as edited)."""
        panel = self.panel
        preds, dataset, doc = panel.preds, panel.dataset(), panel.doc
        if preds is None or dataset is None:
            return
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            frames: list[tuple[str, ImageAnnotation]] = []
            counts: list[tuple[str, int]] = []
            unreadable = 0
            for name in dataset.images:
                ann: ImageAnnotation | None
                if name == doc.name and doc.ann is not None:
                    ann = doc.ann
                else:
                    try:
                        ann, _path = dataset.load(name, remember=False)
                    except AnnotationFileError:
                        unreadable += 1
                        continue
                if ann is None or not ann.boxes:
                    continue
                try:
                    frame = preds.frame(name, ann.width, ann.height)
                except AnnotationFileError:  # a bad frame in a lazily read file
                    unreadable += 1
                    continue
                frames.append((name, ann))
                if frame is not None:
                    rows = disagreements(ann, frame, panel.box_threshold, panel.rel_threshold,
                                         preds.predicates)
                    counts.append((name, len(rows)))
            predicates = list(panel.labels.predicates)
            self.evaluation = evaluate(frames, preds, predicates, "sgdet", 0.5,
                                       DEFAULT_ROBOT_LABEL)
        finally:
            QApplication.restoreOverrideCursor()
        self.order = sorted(counts, key=lambda c: -c[1])
        self.list.clear()
        self.list.show()
        for name, n in self.order:
            item = QListWidgetItem(f"{n:4d}  {name}")
            item.setData(Qt.ItemDataRole.UserRole, name)
            self.list.addItem(item)
        self.summary.setText(headline(self.evaluation)
                             + (f"; {unreadable} unreadable file(s) skipped" if unreadable
                                else ""))
        self.model.set_counts(counts)

    def next_frame(self) -> None:
        """N with ranking on: the next frame down the list (from the top after the last)."""
        if not self.model.ranked:
            self.run()
        if not any(self.model.counts.values()):
            self.panel.status("No frame disagrees with the predictions", 4000)
            return
        target = self.model.next_after(self.panel.doc.name or None)
        if target is None:
            self.panel.status("No other frame disagrees with the predictions", 4000)
            return
        self.open_image(target)
