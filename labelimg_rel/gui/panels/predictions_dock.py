"""The Predictions dock: a model's boxes and relations reviewed on the canvas.

On a frame without labels the predictions above the thresholds are pending (dashed violet,
score on hover): Enter accepts all shown, a click accepts one (a relation brings its boxes),
Del rejects the one under the pointer, Esc rejects all; what is accepted goes through the
edit controller as one undo step. On a labelled frame the dock lists where model and labels
disagree (``prediction_review.py``); a row selects what it names, predicted triples that
are not labelled are shown as suggestions (click accepts) and unlabelled boxes as pending.

A component: it receives the document, the edit controller, the canvas, the label set, the
suggestions and frame-ranking models, a reporter (status messages, error boxes) and two
callables (the open dataset, opening an image) and offers its dock, its File-menu action and
signals; the window places them. It never sees the window.
"""

from __future__ import annotations

import os
from collections.abc import Callable

from PyQt5.QtCore import QEvent, QLineF, QObject, Qt, pyqtSignal
from PyQt5.QtGui import QKeyEvent, QMouseEvent
from PyQt5.QtWidgets import (
    QAction,
    QCheckBox,
    QDockWidget,
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QPushButton,
    QSlider,
    QUndoCommand,
    QVBoxLayout,
    QWidget,
)

from ...dataset import Dataset
from ...errors import AnnotationFileError, ModelError
from ...formats.predictions_files import detect, parse_json
from ...model import LabelSet
from ...prediction_review import Disagreement, disagreements
from ...predictions import FramePrediction, PredictionSet, load_predictions
from ...predictions_rank import FrameRanking
from ...view_state import Suggestions
from .. import commands as cmd
from ..canvas.predicted_items import PredictedBoxItem, PredictedRelationItem, item_at
from ..canvas.scene import AnnotationScene
from ..canvas.view import CanvasView
from ..document import AnnotationDocument
from ..editing import EditController
from ..reporting import Reporter
from ..window_layout import scrolled
from .predictions_ranking import Ranking

FILE_FILTER = "Predictions (*.json);;All files (*)"
Pending = PredictedBoxItem | PredictedRelationItem


def slider_tip(kind: str) -> str:
    """What a threshold slider hides and shows, and that the ranking follows it (the sliders
    had no tooltip at all)."""
    if kind == "box":
        what = ("Predicted boxes scored below this are hidden: not pending on an unlabelled "
                "frame, not listed as a possible missing box on a labelled one.")
    else:
        what = ("Predicted relations scored below this are hidden: not pending on an "
                "unlabelled frame, not suggested as a possible missing label on a labelled "
                "one, where a labelled relation the model scores below it is listed as a "
                "possible label error.")
    return (f"{what} The frame ranking (the Files list's order and N) counts disagreements "
            "at these thresholds and ranks the frames anew once the slider settles.")


class PredictionsPanel(QWidget):
    """The dock's widget and the controller of pending predictions on the canvas."""

    select_requested = pyqtSignal(list, list)  # relation ids, box ids: select these
    labels_changed = pyqtSignal()  # an accept added a label or predicate to the set

    def __init__(self, doc: AnnotationDocument, editor: EditController, scene: AnnotationScene,
                 view: CanvasView, labels: LabelSet, suggestions: Suggestions,
                 ranking: FrameRanking, dataset: Callable[[], Dataset | None], report: Reporter,
                 open_image: Callable[[str], object], parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.doc, self.editor, self.scene, self.view = doc, editor, scene, view
        self.labels, self.suggestions, self.frame_ranking = labels, suggestions, ranking
        self.dataset, self.report = dataset, report
        self.preds: PredictionSet | None = None
        self.companion: str | None = None  # read beside the predictions (SGB info, COCO file)
        self.folder: str | None = None  # the image folder the predictions were loaded for
        self.frame: FramePrediction | None = None
        self.frame_error = ""  # why the open frame's predictions could not be read
        self.pending_mode = False  # the frame had no labels when opened
        self.accepted: dict[int, int] = {}  # predicted box index -> box id made from it
        self.made: dict[int, int] = {}  # every box id made so far (an undone one may be redone)
        self.rejected_boxes: set[int] = set()
        self.rejected_rels: set[int] = set()
        self.items: list[Pending] = []
        self.hovered: Pending | None = None
        self.rows: list[Disagreement] = []
        self._applying = False  # our own accept is being pushed: redraw once, after it
        self.ranking = Ranking(self, ranking, open_image)
        self.source = QLabel("No predictions loaded (File → Load Predictions…)")
        self.source.setWordWrap(True)
        self.box_slider, self.box_value = self._slider(50, "box")
        self.rel_slider, self.rel_value = self._slider(20, "relation")
        self.counts = QLabel("")
        self.counts.setWordWrap(True)
        self.list = QListWidget()
        self.list.setWordWrap(True)
        self.list.itemClicked.connect(self._row_clicked)
        self.rank_button = QPushButton("Score and rank frames")
        self.rank_button.setToolTip("Score the model on every labelled frame (SGB's recall) and "
                                    "list frames by disagreement")
        self.rank_button.clicked.connect(self.ranking.run)
        # Short: a checkbox does not wrap, and the longer text made the panel wider than a
        # 364 px dock (at a 10 pt font), which cut the sliders' values off at the right.
        self.n_follows = QCheckBox("Rank frames by disagreement")
        self.n_follows.setToolTip("Sort the Files list by how much model and labels disagree, "
                                  "most first, and let N step down that order (the same "
                                  "choice as the Files list's Order box)")
        self.n_follows.toggled.connect(ranking.set_active)
        ranking.observers.append(self._ranking_changed)
        layout = QVBoxLayout(self)
        layout.addWidget(self.source)
        for text, slider, value in (("Boxes ≥", self.box_slider, self.box_value),
                                    ("Relations ≥", self.rel_slider, self.rel_value)):
            row = QHBoxLayout()
            row.addWidget(QLabel(text))
            row.addWidget(slider, 1)
            row.addWidget(value)
            layout.addLayout(row)
        layout.addWidget(self.counts)
        layout.addWidget(self.list, 1)
        layout.addWidget(self.rank_button)
        layout.addWidget(self.n_follows)
        layout.addWidget(self.ranking.summary)
        layout.addWidget(self.ranking.list, 1)
        self.dock = QDockWidget("Predictions", parent)
        self.dock.setObjectName("predictions_dock")
        self.dock.setWidget(scrolled(self))  # its two lists never grow the window past the screen
        self.dock.hide()  # until predictions are loaded
        self.load_action = QAction("Load &Predictions…", parent)
        self.load_action.setToolTip("A scene-graph model's output (SGB custom_prediction.json, "
                                    "labelimg-rel-predictions JSON, COCO results) to review and "
                                    "score")
        self.load_action.triggered.connect(self.choose)
        doc.reset.connect(self.refresh)
        doc.edited.connect(self._edited)
        view.escape_pressed.connect(self.reject_all)
        self._view: QObject = view  # the canvas whose mouse and Del we see (by identity)
        self._viewport: QObject | None = view.viewport()
        if self._viewport is not None:
            self._viewport.installEventFilter(self)
        view.installEventFilter(self)

    def _slider(self, value: int, kind: str) -> tuple[QSlider, QLabel]:
        slider = QSlider(Qt.Orientation.Horizontal)
        slider.setRange(0, 100)
        slider.setValue(value)
        slider.setToolTip(slider_tip(kind))
        label = QLabel(f"{value / 100:.2f}")
        label.setToolTip(slider.toolTip())
        label.setMinimumWidth(label.fontMetrics().horizontalAdvance("0.00") + 4)  # never cut

        def moved(v: int) -> None:
            label.setText(f"{v / 100:.2f}")
            self.redraw()
            self._list_disagreements(True)
            self.ranking.thresholds_moved()  # the frames are ranked anew once it settles

        slider.valueChanged.connect(moved)
        return slider, label

    @property
    def box_threshold(self) -> float:
        return self.box_slider.value() / 100

    @property
    def rel_threshold(self) -> float:
        return self.rel_slider.value() / 100

    # ---- loading ----------------------------------------------------------------------------
    def choose(self) -> None:
        dataset = self.dataset()
        start = dataset.image_dir if dataset else ""
        path, _ = QFileDialog.getOpenFileName(self.window(), "Load predictions", start,
                                              FILE_FILTER)
        if not path:
            return
        companion = None
        try:
            if detect(parse_json(path)) == "coco":
                companion, _ = QFileDialog.getOpenFileName(
                    self.window(), "The COCO file naming these results' images and categories",
                    os.path.dirname(path), FILE_FILTER)
                if not companion:
                    return
        except AnnotationFileError as exc:
            self.report.error("Cannot load predictions", str(exc))
            return
        self.load(path, companion)

    def load(self, path: str, companion: str | None = None) -> bool:
        """Read ``path`` for the open folder; the open frame shows them at once. SGB's output
        is read lazily: a frame's numbers are converted when it is shown (or ranked)."""
        dataset = self.dataset()
        if dataset is None:
            self.report.error("Cannot load predictions", "Open an image folder first.")
            return False
        try:
            preds = load_predictions(path, dataset.images, self.labels, companion, lazy=True)
        except AnnotationFileError as exc:
            self.report.error("Cannot load predictions", str(exc))
            return False
        self.preds, self.folder, self.companion = preds, dataset.image_dir, companion
        self.ranking.clear()
        self.frame_ranking.set_available(True)
        self.source.setText(f"{os.path.basename(path)}: {preds.summary()}")
        self.source.setToolTip("\n".join(["Named in the predictions, not in the folder:"]
                                         + preds.missing[:40]) if preds.missing else path)
        self.dock.show()
        self.dock.raise_()
        self.report.message(f"Loaded predictions: {preds.summary()}", 8000)
        self.refresh()
        return True

    def unload(self, why: str) -> None:
        self.preds = None
        self.ranking.clear()
        self.frame_ranking.set_available(False)
        self.source.setText(why)

    # ---- the open frame ----------------------------------------------------------------------
    def refresh(self) -> None:
        """A new frame (or new predictions): pending items or the disagreement list anew."""
        self._clear_items()
        self.accepted, self.made, self.rejected_boxes, self.rejected_rels = {}, {}, set(), set()
        dataset = self.dataset()
        if self.preds is not None and (dataset is None or dataset.image_dir != self.folder):
            # another folder: its frames are not the ones predicted
            self.unload("Predictions unloaded: another folder was opened")
        ann, name = self.doc.ann, self.doc.name
        self.frame, self.frame_error = None, ""
        if self.preds is not None and ann is not None and name:
            try:
                self.frame = self.preds.frame(name, ann.width, ann.height)
            except AnnotationFileError as exc:
                self.frame_error = str(exc)
                self.report.message(f"This frame's predictions are unreadable: {exc}", 8000)
        self.pending_mode = self.frame is not None and ann is not None and not ann.boxes \
            and not self.doc.read_only
        self.redraw()
        self._list_disagreements(True)

    def _edited(self) -> None:
        """After an edit (an accept, an undo): forget boxes that are gone, redraw, relist."""
        ann, f = self.doc.ann, self.frame
        if ann is None or f is None or self._applying:
            return
        self.accepted = {i: b for i, b in self.made.items() if b in ann.boxes
                         and ann.boxes[b].label == f.labels[i]}
        self.redraw()
        self._list_disagreements(False)

    def _shown_boxes(self) -> list[int]:
        f = self.frame
        if f is None:
            return []
        if self.pending_mode:
            return [i for i in range(len(f.boxes)) if f.scores[i] >= self.box_threshold
                    and i not in self.rejected_boxes and i not in self.accepted]
        return [d.pred_box for d in self.rows if d.kind == "box" and d.pred_box is not None
                and d.pred_box not in self.rejected_boxes and d.pred_box not in self.accepted]

    def _shown_relations(self, boxes: list[int]) -> list[int]:
        f, ann = self.frame, self.doc.ann
        if f is None or ann is None or not self.pending_mode:
            return []
        ends = set(boxes) | set(self.accepted)
        out = []
        for r, (s, o) in enumerate(f.pairs):
            s, o = int(s), int(o)
            if f.rel_scores[r] < self.rel_threshold or r in self.rejected_rels or s == o \
                    or s not in ends or o not in ends:
                continue
            if s in self.accepted and o in self.accepted and ann.find_relation(
                    self.accepted[s], f.predicates[r], self.accepted[o]) is not None:
                continue  # accepted already
            out.append(r)
        return out

    def _rect(self, f: FramePrediction, i: int) -> tuple[float, float, float, float]:
        bid, ann = self.accepted.get(i), self.doc.ann
        x1, y1, x2, y2 = (ann.boxes[bid].rect if ann is not None and bid is not None
                          and bid in ann.boxes else f.boxes[i])
        return float(x1), float(y1), float(x2), float(y2)

    def redraw(self) -> None:
        self._clear_items()
        f = self.frame
        if f is None:
            self._update_counts()
            return
        boxes = self._shown_boxes()
        for i in boxes:
            box = PredictedBoxItem(i, f.labels[i], float(f.scores[i]), self._rect(f, i))
            self.scene.addItem(box)
            self.items.append(box)
        for r in self._shown_relations(boxes):
            s, o = (self._rect(f, int(v)) for v in f.pairs[r])
            line = QLineF((s[0] + s[2]) / 2, (s[1] + s[3]) / 2, (o[0] + o[2]) / 2,
                          (o[1] + o[3]) / 2)
            text = f"{f.labels[f.pairs[r][0]]} {f.predicates[r]} {f.labels[f.pairs[r][1]]}"
            rel = PredictedRelationItem(r, f.predicates[r], text, float(f.rel_scores[r]), line)
            self.scene.addItem(rel)
            self.items.append(rel)
        self._update_counts()

    def _clear_items(self) -> None:
        for item in self.items:
            scene = item.scene()
            if scene is not None:
                scene.removeItem(item)
        self.items, self.hovered = [], None

    def _update_counts(self) -> None:
        n_boxes = sum(isinstance(i, PredictedBoxItem) for i in self.items)
        n_rels = len(self.items) - n_boxes
        if self.frame is None:
            self.counts.setText(f"Unreadable: {self.frame_error}" if self.frame_error else
                                "No predictions for this frame." if self.preds else "")
        elif self.pending_mode:
            self.counts.setText(f"Pending: {n_boxes} of {len(self.frame.boxes)} boxes, {n_rels} "
                                f"of {len(self.frame.pairs)} relations")
            self.counts.setToolTip("Enter accepts all shown, a click accepts one, Del rejects "
                                   "the one under the pointer, Esc rejects all")
        else:
            self.counts.setText(f"{len(self.rows)} disagreement(s) with the labels")

    @property
    def pending(self) -> bool:
        return bool(self.items)

    # ---- accepting and rejecting -------------------------------------------------------------
    def accept(self, boxes: list[int], relations: list[int], text: str) -> bool:
        """``boxes`` and ``relations`` (with the boxes they need) as one undo step."""
        doc, f = self.doc, self.frame
        if doc.ann is None or f is None or not self.editor.editable():
            return False
        need = list(dict.fromkeys([*boxes, *(int(v) for r in relations for v in f.pairs[r])]))
        need = [i for i in need if i not in self.accepted]
        preview = doc.ann.copy()
        made: dict[int, int] = {}
        commands: list[QUndoCommand] = []
        for i in need:
            x1, y1, x2, y2 = (int(round(v)) for v in f.boxes[i])
            command = cmd.AddBox(doc, f.labels[i], (x1, y1, x2, y2))
            command.box_id = made[i] = preview.add_box(command.label, command.rect).id
            command.rect = preview.boxes[command.box_id].rect
            commands.append(command)
        ids = {**self.accepted, **made}
        for r in relations:
            s, p, o = ids[int(f.pairs[r][0])], f.predicates[r], ids[int(f.pairs[r][1])]
            try:
                preview.add_relation(s, p, o)
            except ModelError:
                continue  # a duplicate or a self-relation: nothing to add
            commands.append(cmd.AddRelation(doc, s, p, o))
        grew = False
        for i in need:
            grew = self.labels.add_class(f.labels[i]) or grew
        for r in relations:
            grew = self.labels.add_predicate(f.predicates[r]) or grew
        if grew:
            self.labels_changed.emit()
        self.accepted.update(made)
        self.made.update(made)
        self._applying = True
        try:
            done = bool(commands) and self.editor.apply(text, commands)
        finally:
            self._applying = False
        if not done:
            for i in made:
                self.accepted.pop(i, None)
            return False
        self._edited()
        self.report.message(f"{text}: {len(need)} box(es), {len(commands) - len(need)} relation(s)",
                    5000)
        return True

    def accept_shown(self) -> bool:
        """Enter: accept what is shown; False when nothing is (Enter then does its next job)."""
        boxes = self._shown_boxes()
        rels = self._shown_relations(boxes)
        if not boxes and not rels:
            return False
        return self.accept(boxes, rels, f"Accept {len(boxes)} predicted boxes and "
                                        f"{len(rels)} relations")

    def accept_item(self, item: Pending) -> bool:
        f = self.frame
        if f is None:
            return False
        if isinstance(item, PredictedBoxItem):
            return self.accept([item.index], [], f"Accept predicted {f.labels[item.index]}")
        return self.accept([], [item.index], f"Accept predicted {f.predicates[item.index]}")

    def reject_item(self, item: Pending) -> None:
        (self.rejected_boxes if isinstance(item, PredictedBoxItem)
         else self.rejected_rels).add(item.index)
        self.redraw()
        self.report.message("Prediction rejected", 3000)

    def reject_all(self) -> None:
        if self.pending:
            self.rejected_boxes |= {i.index for i in self.items if isinstance(i, PredictedBoxItem)}
            self.rejected_rels |= {i.index for i in self.items
                                   if isinstance(i, PredictedRelationItem)}
            self.redraw()

    # ---- the canvas's mouse and Del ---------------------------------------------------------
    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        # Only with pending items, and by identity: while the window is torn down its view's
        # wrapper is gone before the viewport stops sending events.
        if not self.items or event is None:
            return False
        kind = event.type()
        if obj is self._viewport and isinstance(event, QMouseEvent):
            if kind == QEvent.Type.MouseMove:
                self.hovered = item_at(self.scene, self.view.mapToScene(event.pos()))
            elif kind == QEvent.Type.MouseButtonPress and \
                    event.button() == Qt.MouseButton.LeftButton:
                item = item_at(self.scene, self.view.mapToScene(event.pos()))
                if item is not None:
                    self.accept_item(item)
                    return True
        elif obj is self._view and self.hovered is not None and \
                isinstance(event, QKeyEvent) and \
                kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress) and \
                event.key() == Qt.Key.Key_Delete:
            event.accept()
            if kind == QEvent.Type.KeyPress:
                self.reject_item(self.hovered)
            return True
        return False

    # ---- labelled frames: the disagreement list -----------------------------------------------
    def _list_disagreements(self, show_on_canvas: bool) -> None:
        self.list.clear()
        ann, f = self.doc.ann, self.frame
        self.rows = []
        if ann is not None and f is not None and not self.pending_mode and self.preds:
            self.rows = disagreements(ann, f, self.box_threshold, self.rel_threshold,
                                      self.preds.predicates)
        for d in self.rows:
            item = QListWidgetItem(d.text)
            item.setToolTip(d.text)
            self.list.addItem(item)
        if show_on_canvas and not self.pending_mode:
            missing = [d.triple for d in self.rows if d.kind == "missing" and d.triple]
            # Lowest score first: a pair holds one suggestion, the strongest one wins.
            self.suggestions.replace(reversed(missing))
            self.redraw()
        self._update_counts()

    def _row_clicked(self, item: QListWidgetItem) -> None:
        row = self.list.row(item)
        if not 0 <= row < len(self.rows):
            return
        d = self.rows[row]
        if d.relation_id is not None:
            self.select_requested.emit([d.relation_id], [])
        elif d.box_ids:
            self.select_requested.emit([], list(d.box_ids))
        elif d.pred_box is not None and self.frame is not None:
            x1, y1, x2, y2 = (float(v) for v in self.frame.boxes[d.pred_box])
            self.view.centerOn((x1 + x2) / 2, (y1 + y2) / 2)
        self.report.message(d.text, 6000)

    # ---- ranking -----------------------------------------------------------------------------
    def _ranking_changed(self) -> None:
        """The frame-ranking model changed (here, in the Files list or by a new ranking)."""
        on = self.frame_ranking.active
        if self.n_follows.isChecked() != on:
            self.n_follows.setChecked(on)
        if on and self.preds is not None and not self.frame_ranking.ranked:
            self.ranking.run()  # asked for before any ranking: make one

    def next_ranked(self) -> None:
        """N while frames are ranked: the next frame down the ranking."""
        self.ranking.next_frame()
