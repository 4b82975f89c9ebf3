"""Frames ranked by how much model and labels disagree, and the model's SGB figures on them
(shown in the Predictions dock and the Statistics view)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication, QLabel, QListWidget, QListWidgetItem

from ...effector import DEFAULT_ROBOT_LABEL
from ...errors import AnnotationFileError
from ...prediction_review import disagreements
from ...sgg_eval import Evaluation, evaluate

if TYPE_CHECKING:
    from .predictions_dock import PredictionsPanel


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
    def __init__(self, panel: PredictionsPanel) -> None:
        self.panel = panel
        self.order: list[tuple[str, int]] = []  # (frame, disagreements), most first
        self.evaluation: Evaluation | None = None
        self.summary = QLabel("")
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.list = QListWidget()
        self.list.hide()  # until frames are ranked
        self.list.itemClicked.connect(
            lambda item: self.panel.w.open_image(item.data(Qt.UserRole)))

    def clear(self) -> None:
        self.order, self.evaluation = [], None
        self.summary.setText("")
        self.list.clear()
        self.list.hide()

    def run(self) -> None:
        """Read every labelled frame the predictions name (the open one as edited)."""
        w, preds = self.panel.w, self.panel.preds
        if preds is None or w.dataset is None:
            return
        QApplication.setOverrideCursor(Qt.WaitCursor)
        try:
            frames, unreadable = [], 0
            for name in w.dataset.images:
                if name == w.current and w.doc.ann is not None:
                    ann = w.doc.ann
                else:
                    try:
                        ann, _path = w.dataset.load(name, remember=False)
                    except AnnotationFileError:
                        unreadable += 1
                        continue
                if ann is not None and ann.boxes:
                    frames.append((name, ann))
            counts = []
            for name, ann in frames:
                frame = preds.frame(name, ann.width, ann.height)
                if frame is not None:
                    rows = disagreements(ann, frame, self.panel.box_threshold,
                                         self.panel.rel_threshold, preds.predicates)
                    counts.append((name, len(rows)))
            self.order = sorted(counts, key=lambda c: -c[1])
            predicates = list(w.labels.predicates)
            self.evaluation = evaluate(frames, preds, predicates, "sgdet", 0.5,
                                       DEFAULT_ROBOT_LABEL)
        finally:
            QApplication.restoreOverrideCursor()
        self.list.clear()
        self.list.show()
        for name, n in self.order:
            item = QListWidgetItem(f"{n:4d}  {name}")
            item.setData(Qt.UserRole, name)
            self.list.addItem(item)
        self.summary.setText(headline(self.evaluation)
                             + (f"; {unreadable} unreadable file(s) skipped" if unreadable
                                else ""))

    def next_frame(self) -> None:
        """N with ranking on: the next frame down the list (from the top after the last)."""
        w = self.panel.w
        if not self.order:
            self.run()
        names = [n for n, count in self.order if count]
        if not names:
            w.statusBar().showMessage("No frame disagrees with the predictions", 4000)
            return
        after = names.index(w.current) + 1 if w.current in names else 0
        rest = [n for n in names[after:] + names[:after] if n != w.current]  # wraps around
        if not rest:
            w.statusBar().showMessage("No other frame disagrees with the predictions", 4000)
            return
        w.open_image(rest[0])
