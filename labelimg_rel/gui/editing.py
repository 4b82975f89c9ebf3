"""User intents on the open image turned into validated undo commands.

The window, the canvas keys and the panels all call these, so "create a relation" means the same
thing whether it came from R, a predicate button, a number key or a right drag.
"""

from __future__ import annotations

from collections.abc import Callable

from PyQt5.QtCore import QObject, pyqtSignal
from PyQt5.QtWidgets import QWidget

from ..errors import ModelError
from ..model import LabelSet
from . import commands as cmd
from .dialogs import ask_choice
from .document import AnnotationDocument
from .scene import AnnotationScene

DUPLICATE_OFFSET = 10


class EditController(QObject):
    message = pyqtSignal(str)
    labels_changed = pyqtSignal()

    def __init__(self, doc: AnnotationDocument, scene: AnnotationScene, labels: LabelSet,
                 parent_widget: QWidget) -> None:
        super().__init__(parent_widget)
        self.doc, self.scene, self.labels = doc, scene, labels
        self.parent_widget = parent_widget
        self.last_label: str | None = labels.classes[0] if labels.classes else None
        self.last_predicate: str | None = None
        # Replaceable so tests and scripted use can answer without a modal dialog.
        self.ask: Callable[[str, list[str], str | None, str], str | None] = \
            lambda title, items, current, hint: ask_choice(parent_widget, title, items, current,
                                                           hint)

    def _push(self, command: cmd.QUndoCommand) -> bool:
        if self.doc.read_only:
            self.message.emit(f"Read-only: {self.doc.read_only_reason}")
            return False
        return self.doc.push(command)

    def _remember_label(self, label: str) -> None:
        self.last_label = label
        if self.labels.add_class(label):
            self.labels_changed.emit()

    # ---- boxes ----------------------------------------------------------------------------
    def create_box(self, rect: tuple[float, float, float, float]) -> int | None:
        if self.doc.ann is None or self.doc.read_only:
            self.message.emit("This image is read-only")
            return None
        label = self.ask("Box label", self.labels.classes, self.last_label, "")
        if not label:
            return None
        self._remember_label(label)
        command = cmd.AddBox(self.doc, label, tuple(int(round(v)) for v in rect))
        self._push(command)
        self.scene.select_only([command.box_id] if command.box_id else [])
        return command.box_id

    def relabel(self, box_id: int) -> None:
        ann = self.doc.ann
        if ann is None or box_id not in ann.boxes:
            return
        label = self.ask("Change label", self.labels.classes, ann.boxes[box_id].label, "")
        if label and label != ann.boxes[box_id].label:
            self._remember_label(label)
            self._push(cmd.RelabelBox(self.doc, box_id, label))

    def delete_selected(self) -> None:
        boxes = self.scene.selected_box_ids()
        rels = [r for r in self.scene.selected_relation_ids()
                if self.doc.ann and r in self.doc.ann.relations
                and not {self.doc.ann.relations[r].subject_id,
                         self.doc.ann.relations[r].object_id} & set(boxes)]
        if rels:
            self._push(cmd.DeleteRelations(self.doc, rels))
        if boxes:
            self._push(cmd.DeleteBoxes(self.doc, boxes))

    def duplicate_selected(self) -> None:
        ann = self.doc.ann
        if ann is None:
            return
        new_ids = []
        for bid in self.scene.selected_box_ids():
            box = ann.boxes[bid]
            d = DUPLICATE_OFFSET
            x1, y1, x2, y2 = box.rect
            if x2 + d > ann.width or y2 + d > ann.height:
                d = -d
            command = cmd.AddBox(self.doc, box.label, (x1 + d, y1 + d, x2 + d, y2 + d))
            if self._push(command):
                new_ids.append(command.box_id)
        self.scene.select_only(new_ids)

    def nudge_selected(self, dx: int, dy: int) -> None:
        ann = self.doc.ann
        if ann is None:
            return
        for bid in self.scene.selected_box_ids():
            x1, y1, x2, y2 = ann.boxes[bid].rect
            dx_ok = max(-x1, min(dx, ann.width - x2))
            dy_ok = max(-y1, min(dy, ann.height - y2))
            if dx_ok or dy_ok:
                self._push(cmd.SetBoxRect(self.doc, bid, (x1 + dx_ok, y1 + dy_ok, x2 + dx_ok,
                                                          y2 + dy_ok), "Nudge box",
                                          mergeable=True))

    # ---- relations ------------------------------------------------------------------------
    def create_relation(self, subject_id: int, object_id: int, predicate: str | None = None
                        ) -> int | None:
        ann = self.doc.ann
        if ann is None:
            return None
        if predicate is None:
            s, o = ann.boxes[subject_id], ann.boxes[object_id]
            predicate = self.ask("Predicate", self.labels.predicates, self.last_predicate,
                                 f"{s.label} #{s.id}  →  {o.label} #{o.id}")
            if not predicate:
                return None
        try:
            ann.check_relation(subject_id, predicate, object_id)
        except ModelError as exc:
            self.message.emit(f"Not created: {exc}")
            return None
        command = cmd.AddRelation(self.doc, subject_id, predicate, object_id)
        if not self._push(command):
            return None
        self.last_predicate = predicate
        if self.labels.add_predicate(predicate):
            self.labels_changed.emit()
        self.scene.clear_picks()
        self.message.emit(f"Created #{command.relation_id}: {ann.boxes[subject_id].label} "
                          f"{predicate} {ann.boxes[object_id].label}")
        return command.relation_id

    def relate_picked(self, predicate: str | None = None) -> int | None:
        pair = self.scene.pair()
        if pair is None:
            self.message.emit("Pick a subject box, then an object box")
            return None
        return self.create_relation(pair[0], pair[1], predicate)

    def relate_picked_number(self, n: int) -> None:
        if 1 <= n <= len(self.labels.predicates):
            self.relate_picked(self.labels.predicates[n - 1])

    def set_predicate(self, relation_id: int, predicate: str) -> None:
        ann = self.doc.ann
        if ann is None or ann.relation(relation_id).predicate == predicate:
            return
        rel = ann.relation(relation_id)
        try:
            ann.check_relation(rel.subject_id, predicate, rel.object_id, ignore_id=rel.id)
        except ModelError as exc:
            self.message.emit(f"Not changed: {exc}")
            return
        if self.labels.add_predicate(predicate):
            self.labels_changed.emit()
        self._push(cmd.SetPredicate(self.doc, relation_id, predicate))

    def reverse(self, relation_ids: list[int]) -> None:
        ann = self.doc.ann
        for rid in relation_ids:
            rel = ann.relation(rid)
            try:
                ann.check_relation(rel.object_id, rel.predicate, rel.subject_id, ignore_id=rid)
            except ModelError as exc:
                self.message.emit(f"Not reversed: {exc}")
                continue
            self._push(cmd.ReverseRelation(self.doc, rid))

    def delete_relations(self, relation_ids: list[int]) -> None:
        if relation_ids:
            self._push(cmd.DeleteRelations(self.doc, relation_ids))

    # ---- image ----------------------------------------------------------------------------
    def toggle_verified(self) -> None:
        if self.doc.ann is not None:
            self._push(cmd.SetVerified(self.doc, not self.doc.ann.verified))
