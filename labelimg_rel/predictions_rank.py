"""Frames ranked by how much a model and the labels disagree (Qt-free).

One state, observed by three views: the Predictions dock fills the ranking and has a checkbox
for it, the Files list sorts by it (its Order box), and N (the actions table) steps down it
while it is ``active``. ``available`` says predictions are loaded, so a ranking can be made.

``rank_frames`` makes a ranking from the files: every labelled frame read (``eval_labels``, as
``eval`` reads them) and compared once, keeping the scores its disagreements are judged by
(``predictions_rank_scores``; all frames at once, ``predictions_rank_batch``), so that the
counts follow the threshold sliders without reading anything again. A big folder is ranked
in a worker process (``rank_in_worker``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from multiprocessing.connection import Connection

from .dataset import Dataset
from .effector import DEFAULT_ROBOT_LABEL
from .errors import AnnotationFileError
from .eval_labels import annotation_record, load_eval_batch
from .model import ImageAnnotation, LabelSet
from .predictions import PredictionSet, gc_paused, load_predictions
from .predictions_rank_batch import RankedFrame, record_frame, scores_batch
from .predictions_rank_scores import RankScores
from .sgg_eval import EvalRecord, Evaluation, evaluate


class FrameRanking:
    def __init__(self) -> None:
        self.available = False  # predictions are loaded for the open folder
        self.active = False  # the Files list sorts by the ranking and N steps down it
        self.order: list[str] = []  # ranked frames, most disagreement first
        self.counts: dict[str, int] = {}  # frame -> disagreements, for ranked frames
        self._rank: dict[str, int] = {}
        self.observers: list[Callable[[], None]] = []

    @property
    def ranked(self) -> bool:
        return bool(self.order)

    def _changed(self) -> None:
        for observer in list(self.observers):
            observer()

    def set_available(self, on: bool) -> None:
        """Predictions loaded (True) or dropped (False: the ranking goes, and stops ruling)."""
        self.available = on
        if not on:
            self.order, self.counts, self._rank, self.active = [], {}, {}, False
        self._changed()

    def set_active(self, on: bool) -> None:
        on = bool(on) and self.available
        if on != self.active:
            self.active = on
            self._changed()

    def set_counts(self, counts: list[tuple[str, int]]) -> None:
        """A new ranking: (frame, disagreements); most first, ties in the given order."""
        ranked = sorted(enumerate(counts), key=lambda ic: (-ic[1][1], ic[0]))
        self.order = [name for _i, (name, _n) in ranked]
        self.counts = dict(counts)
        self._rank = {n: i for i, n in enumerate(self.order)}
        self._changed()

    def clear(self) -> None:
        if self.order:
            self.order, self.counts, self._rank = [], {}, {}
            self._changed()

    def rank_of(self, name: str) -> int | None:
        """0 for the frame that disagrees most; None for a frame not ranked."""
        return self._rank.get(name)

    def next_after(self, current: str | None) -> str | None:
        """N: the next frame with disagreements down the ranking after ``current`` (from the
        top after the last, or when ``current`` is not ranked); None when no other frame
        disagrees."""
        names = [n for n in self.order if self.counts.get(n)]
        if current in names:
            after = names.index(current) + 1
            names = names[after:] + names[:after]
        rest = [n for n in names if n != current]
        return rest[0] if rest else None


@dataclass
class RankJob:
    """Everything a ranking reads, so a worker process can make it from the files alone."""

    image_dir: str
    save_dir: str
    save_format: str
    labels: LabelSet
    predictions: str
    companion: str | None
    box_threshold: float
    rel_threshold: float
    predicates: list[str]  # the set mean recall averages over
    edited: tuple[str, ImageAnnotation] | None = None  # the open frame, as the window has it


@dataclass
class RankResult:
    counts: list[tuple[str, int]]  # (frame, disagreements at the job's thresholds), folder order
    evaluation: Evaluation
    unreadable: int  # label files or (lazily read) prediction frames that could not be read
    scores: RankScores  # the counts at any other thresholds


def rank_frames(job: RankJob, preds: PredictionSet | None = None,
                dataset: Dataset | None = None) -> RankResult:
    """Every labelled frame the predictions name, compared with them (disagreement counts at
    the job's thresholds) and scored as SGB does (sgdet, IoU 0.5). ``preds``/``dataset``:
    the window's own, when it ranks in-process."""
    dataset = dataset or Dataset(job.image_dir, job.save_dir, job.save_format)
    if preds is None:
        try:  # all frames at once is faster; a bad frame is then named, not fatal
            preds = load_predictions(job.predictions, dataset.images, job.labels, job.companion)
        except AnnotationFileError:
            preds = load_predictions(job.predictions, dataset.images, job.labels,
                                     job.companion, lazy=True)
    frames: list[tuple[str, EvalRecord]] = []
    scored: list[RankedFrame] = []
    unreadable = 0
    edited_name, edited = job.edited if job.edited else (None, None)
    with gc_paused():
        for name, (rec, error, _notes) in zip(dataset.images,
                                              load_eval_batch(dataset.images, dataset),
                                              strict=True):
            if name == edited_name and edited is not None:
                rec, error = annotation_record(edited), None
            if error is not None:
                unreadable += 1
                continue
            if not isinstance(rec, EvalRecord) or not rec.labels:
                continue
            try:
                frame = preds.frame(name, rec.width, rec.height)
            except AnnotationFileError:
                unreadable += 1
                continue
            frames.append((name, rec))
            if frame is not None:
                scored.append(record_frame(name, rec, frame))
        evaluation = evaluate(frames, preds, job.predicates, "sgdet", 0.5, DEFAULT_ROBOT_LABEL)
        scores = scores_batch(scored, preds.predicates)  # all frames at once
    return RankResult(scores.counts(job.box_threshold, job.rel_threshold), evaluation,
                      unreadable, scores)


def rank_in_worker(job: RankJob, conn: Connection) -> None:
    """A worker process's whole job: the ranking, or the one-line reason it failed."""
    try:
        conn.send(rank_frames(job))
    except (AnnotationFileError, OSError, ValueError) as exc:
        conn.send(str(exc))
    finally:
        conn.close()
