"""The Predictions dock: a model's boxes and relations reviewed on the canvas.

On a frame without labels the predictions above the thresholds are pending (dashed violet,
score on hover): Enter accepts all shown, a click accepts one (a relation brings its boxes),
Del rejects the one under the pointer, Esc rejects all; what is accepted goes through the
edit controller as one undo step. On a labelled frame the dock lists where model and labels
disagree (``prediction_review.py``); a row selects what it names, predicted triples that
are not labelled are shown as suggestions (click accepts) and unlabelled boxes as pending.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from PyQt5.QtCore import QEvent, QLineF, QObject, Qt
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
    QVBoxLayout,
    QWidget,
)

from ...errors import AnnotationFileError, ModelError
from ...formats.predictions_files import detect, parse_json
from ...prediction_review import Disagreement, disagreements
from ...predictions import FramePrediction, PredictionSet, load_predictions
from .. import commands as cmd
from ..canvas.predicted_items import PredictedBoxItem, PredictedRelationItem, item_at
from ..window_layout import scrolled
from .predictions_ranking import Ranking

if TYPE_CHECKING:
    from ..main_window import MainWindow

FILE_FILTER = "Predictions (*.json);;All files (*)"


class PredictionsPanel(QWidget):
    """The dock's widget and the controller of pending predictions on the canvas."""

    def __init__(self, w: MainWindow) -> None:
        super().__init__()
        self.w = w
        self.preds: PredictionSet | None = None
        self.folder: str | None = None  # the image folder the predictions were loaded for
        self.frame: FramePrediction | None = None
        self.pending_mode = False  # the frame had no labels when opened
        self.accepted: dict[int, int] = {}  # predicted box index -> box id made from it
        self.made: dict[int, int] = {}  # every box id made so far (an undone one may be redone)
        self.rejected_boxes: set[int] = set()
        self.rejected_rels: set[int] = set()
        self.items: list[PredictedBoxItem | PredictedRelationItem] = []
        self.hovered: PredictedBoxItem | PredictedRelationItem | None = None
        self.rows: list[Disagreement] = []
        self._applying = False  # our own accept is being pushed: redraw once, after it
        self._view: QObject | None = None  # set by install(): the canvas whose events we see
        self._viewport: QObject | None = None
        self.ranking = Ranking(self)
        self.source = QLabel("No predictions loaded (File → Load Predictions…)")
        self.source.setWordWrap(True)
        self.box_slider, self.box_value = self._slider(50)
        self.rel_slider, self.rel_value = self._slider(20)
        self.counts = QLabel("")
        self.counts.setWordWrap(True)
        self.list = QListWidget()
        self.list.setWordWrap(True)
        self.list.itemClicked.connect(self._row_clicked)
        self.rank_button = QPushButton("Score and rank frames")
        self.rank_button.setToolTip("Score the model on every labelled frame (SGB's recall) and "
                                    "list frames by disagreement")
        self.rank_button.clicked.connect(self.ranking.run)
        self.n_follows = QCheckBox("N: next frame by disagreement")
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
        w.doc.reset.connect(self.refresh)
        w.doc.edited.connect(self._edited)

    def _slider(self, value: int) -> tuple[QSlider, QLabel]:
        slider = QSlider(Qt.Horizontal)
        slider.setRange(0, 100)
        slider.setValue(value)
        label = QLabel(f"{value / 100:.2f}")
        label.setMinimumWidth(32)
        slider.valueChanged.connect(lambda v: (label.setText(f"{v / 100:.2f}"), self.redraw(),
                                               self._list_disagreements(True)))
        return slider, label

    @property
    def box_threshold(self) -> float:
        return self.box_slider.value() / 100

    @property
    def rel_threshold(self) -> float:
        return self.rel_slider.value() / 100

    # ---- loading ----------------------------------------------------------------------------
    def choose(self) -> None:
        start = self.w.dataset.image_dir if self.w.dataset else ""
        path, _ = QFileDialog.getOpenFileName(self.w, "Load predictions", start, FILE_FILTER)
        if not path:
            return
        companion = None
        try:
            if detect(parse_json(path)) == "coco":
                companion, _ = QFileDialog.getOpenFileName(
                    self.w, "The COCO file naming these results' images and categories",
                    os.path.dirname(path), FILE_FILTER)
                if not companion:
                    return
        except AnnotationFileError as exc:
            self.w.report_error("Cannot load predictions", str(exc))
            return
        self.load(path, companion)

    def load(self, path: str, companion: str | None = None) -> bool:
        """Read ``path`` for the open folder; the open frame shows them at once."""
        if self.w.dataset is None:
            self.w.report_error("Cannot load predictions", "Open an image folder first.")
            return False
        try:
            preds = load_predictions(path, self.w.dataset.images, self.w.labels, companion)
        except AnnotationFileError as exc:
            self.w.report_error("Cannot load predictions", str(exc))
            return False
        self.preds, self.folder = preds, self.w.dataset.image_dir
        self.ranking.clear()
        self.source.setText(f"{os.path.basename(path)}: {preds.summary()}")
        self.source.setToolTip("\n".join(["Named in the predictions, not in the folder:"]
                                         + preds.missing[:40]) if preds.missing else path)
        self.w.predictions_dock.show()
        self.w.predictions_dock.raise_()
        self.w.statusBar().showMessage(f"Loaded predictions: {preds.summary()}", 8000)
        self.refresh()
        return True

    # ---- the open frame ----------------------------------------------------------------------
    def refresh(self) -> None:
        """A new frame (or new predictions): pending items or the disagreement list anew."""
        self._clear_items()
        self.accepted, self.made, self.rejected_boxes, self.rejected_rels = {}, {}, set(), set()
        dataset = self.w.dataset
        if self.preds is not None and (dataset is None or dataset.image_dir != self.folder):
            self.preds = None  # another folder: its frames are not the ones predicted
            self.ranking.clear()
            self.source.setText("Predictions unloaded: another folder was opened")
        ann, name = self.w.doc.ann, self.w.current
        self.frame = None
        if self.preds is not None and ann is not None and name is not None:
            self.frame = self.preds.frame(name, ann.width, ann.height)
        self.pending_mode = self.frame is not None and not ann.boxes and not self.w.doc.read_only
        self.redraw()
        self._list_disagreements(True)

    def _edited(self) -> None:
        """After an edit (an accept, an undo): forget boxes that are gone, redraw, relist."""
        ann = self.w.doc.ann
        if ann is None or self.frame is None or self._applying:
            return
        self.accepted = {i: b for i, b in self.made.items() if b in ann.boxes
                         and ann.boxes[b].label == self.frame.labels[i]}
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
        f = self.frame
        if f is None or not self.pending_mode:
            return []
        ends = set(boxes) | set(self.accepted)
        ann = self.w.doc.ann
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

    def _rect(self, i: int) -> tuple[float, float, float, float]:
        bid = self.accepted.get(i)
        if bid is not None and bid in self.w.doc.ann.boxes:
            return tuple(float(v) for v in self.w.doc.ann.boxes[bid].rect)
        return tuple(float(v) for v in self.frame.boxes[i])

    def redraw(self) -> None:
        self._clear_items()
        f = self.frame
        if f is None:
            self._update_counts()
            return
        boxes = self._shown_boxes()
        for i in boxes:
            item = PredictedBoxItem(i, f.labels[i], float(f.scores[i]), self._rect(i))
            self.w.scene.addItem(item)
            self.items.append(item)
        for r in self._shown_relations(boxes):
            s, o = (self._rect(int(v)) for v in f.pairs[r])
            line = QLineF((s[0] + s[2]) / 2, (s[1] + s[3]) / 2, (o[0] + o[2]) / 2,
                          (o[1] + o[3]) / 2)
            text = f"{f.labels[f.pairs[r][0]]} {f.predicates[r]} {f.labels[f.pairs[r][1]]}"
            item = PredictedRelationItem(r, f.predicates[r], text, float(f.rel_scores[r]), line)
            self.w.scene.addItem(item)
            self.items.append(item)
        self._update_counts()

    def _clear_items(self) -> None:
        for item in self.items:
            if item.scene() is not None:
                item.scene().removeItem(item)
        self.items, self.hovered = [], None

    def _update_counts(self) -> None:
        n_boxes = sum(isinstance(i, PredictedBoxItem) for i in self.items)
        n_rels = len(self.items) - n_boxes
        if self.frame is None:
            self.counts.setText("No predictions for this frame." if self.preds else "")
        elif self.pending_mode:
            self.counts.setText(f"Pending: {n_boxes} of {len(self.frame.boxes)} boxes, {n_rels} "
                                f"of {len(self.frame.pairs)} relations")
            self.counts.setToolTip("Enter accepts all shown, a click accepts one, Del rejects "
                                   "the one under the pointer, Esc rejects all")
        else:
            self.counts.setText(f"{len(self.rows)} disagreement(s) with the labels")

    @property
    def pending(self) -> bool:
        return any(isinstance(i, (PredictedBoxItem, PredictedRelationItem)) for i in self.items)

    # ---- accepting and rejecting -------------------------------------------------------------
    def accept(self, boxes: list[int], relations: list[int], text: str) -> bool:
        """``boxes`` and ``relations`` (with the boxes they need) as one undo step."""
        doc, f = self.w.doc, self.frame
        if doc.ann is None or f is None or not self.w.editor.editable():
            return False
        need = list(dict.fromkeys([*boxes, *(int(v) for r in relations for v in f.pairs[r])]))
        need = [i for i in need if i not in self.accepted]
        preview = doc.ann.copy()
        made: dict[int, int] = {}
        commands = []
        for i in need:
            command = cmd.AddBox(doc, f.labels[i], tuple(int(round(v)) for v in f.boxes[i]))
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
        for i in need:
            self.w.labels.add_class(f.labels[i])
        for r in relations:
            if self.w.labels.add_predicate(f.predicates[r]):
                self.w.relations_panel.set_predicates(self.w.labels.predicates)
        self.accepted.update(made)
        self.made.update(made)
        self._applying = True
        try:
            done = bool(commands) and self.w.editor.apply(text, commands)
        finally:
            self._applying = False
        if not done:
            for i in made:
                self.accepted.pop(i, None)
            return False
        self._edited()
        self.w.statusBar().showMessage(f"{text}: {len(need)} box(es), "
                                       f"{len(commands) - len(need)} relation(s)", 5000)
        return True

    def accept_shown(self) -> bool:
        boxes = self._shown_boxes()
        rels = self._shown_relations(boxes)
        if not boxes and not rels:
            return False
        return self.accept(boxes, rels, f"Accept {len(boxes)} predicted boxes and "
                                        f"{len(rels)} relations")

    def accept_item(self, item: PredictedBoxItem | PredictedRelationItem) -> bool:
        f = self.frame
        if isinstance(item, PredictedBoxItem):
            return self.accept([item.index], [], f"Accept predicted {f.labels[item.index]}")
        return self.accept([], [item.index], f"Accept predicted {f.predicates[item.index]}")

    def reject_item(self, item: PredictedBoxItem | PredictedRelationItem) -> None:
        (self.rejected_boxes if isinstance(item, PredictedBoxItem)
         else self.rejected_rels).add(item.index)
        self.redraw()
        self.w.statusBar().showMessage("Prediction rejected", 3000)

    def reject_all(self) -> None:
        if self.pending:
            self.rejected_boxes |= {i.index for i in self.items if isinstance(i, PredictedBoxItem)}
            self.rejected_rels |= {i.index for i in self.items
                                   if isinstance(i, PredictedRelationItem)}
            self.redraw()

    def enter(self) -> None:
        if not self.accept_shown():
            self.w.carry.enter()

    # ---- the canvas's mouse and Del ---------------------------------------------------------
    def eventFilter(self, obj: QObject, event: QEvent) -> bool:  # noqa: N802
        # Only with pending items, and by identity: while the window is torn down its view's
        # wrapper is gone before the viewport stops sending events.
        if not self.items:
            return False
        kind = event.type()
        if obj is self._viewport:
            if kind == QEvent.MouseMove:
                self.hovered = item_at(self.w.scene, self.w.view.mapToScene(event.pos()))
            elif kind == QEvent.MouseButtonPress and event.button() == Qt.LeftButton:
                item = item_at(self.w.scene, self.w.view.mapToScene(event.pos()))
                if item is not None:
                    self.accept_item(item)
                    return True
        elif obj is self._view and self.hovered is not None and \
                kind in (QEvent.ShortcutOverride, QEvent.KeyPress) and \
                event.key() == Qt.Key_Delete:
            event.accept()
            if kind == QEvent.KeyPress:
                self.reject_item(self.hovered)
            return True
        return False

    # ---- labelled frames: the disagreement list -----------------------------------------------
    def _list_disagreements(self, show_on_canvas: bool) -> None:
        self.list.clear()
        ann, f = self.w.doc.ann, self.frame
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
            self.w.suggestions.replace(reversed(missing))
            self.redraw()
        self._update_counts()

    def _row_clicked(self, item: QListWidgetItem) -> None:
        row = self.list.row(item)
        if not 0 <= row < len(self.rows):
            return
        d = self.rows[row]
        if d.relation_id is not None:
            self.w.scene.select_only(relation_ids=[d.relation_id])
            self.w.relations_panel.select_ids([d.relation_id], emit=False)
        elif d.box_ids:
            self.w.scene.select_only(box_ids=list(d.box_ids))
        elif d.pred_box is not None:
            x1, y1, x2, y2 = self.frame.boxes[d.pred_box]
            self.w.view.centerOn((x1 + x2) / 2, (y1 + y2) / 2)
        self.w.statusBar().showMessage(d.text, 6000)


def install(w: MainWindow) -> PredictionsPanel:
    """The Predictions dock (hidden until predictions are loaded), File → Load Predictions…,
    Esc and Del on pending predictions, N by disagreement (the window sends Enter to
    ``panel.enter`` first)."""
    panel = PredictionsPanel(w)
    dock = QDockWidget("Predictions", w)
    dock.setObjectName("predictions_dock")
    dock.setWidget(scrolled(panel))  # its two lists never grow the window past the screen
    w.addDockWidget(Qt.RightDockWidgetArea, dock)
    w.tabifyDockWidget(w.issues_dock, dock)
    dock.hide()
    w.predictions_dock = dock
    action = QAction("Load &Predictions…", w)
    action.setToolTip("A scene-graph model's output (SGB custom_prediction.json, "
                      "labelimg-rel-predictions JSON, COCO results) to review and score")
    action.triggered.connect(panel.choose)
    w.acts.menu("file").insertAction(w.acts.save, action)
    w.acts.load_predictions = action
    w.view.escape_pressed.connect(panel.reject_all)
    panel._view, panel._viewport = w.view, w.view.viewport()
    panel._viewport.installEventFilter(panel)
    panel._view.installEventFilter(panel)
    w.acts.next_issue.triggered.disconnect()
    w.acts.next_issue.triggered.connect(
        lambda: panel.ranking.next_frame() if panel.n_follows.isChecked() else w.next_with_issues())
    return panel
