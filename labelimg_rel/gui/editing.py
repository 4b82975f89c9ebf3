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
from ..spatial import suggest_missing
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
        self.inverse_completion = True
        self.confirm: Callable[[str], bool] = self._ask_yes_no
        # Replaceable so tests and scripted use can answer without a modal dialog.
        self.ask: Callable[[str, list[str], str | None, str], str | None] = \
            lambda title, items, current, hint: ask_choice(parent_widget, title, items, current,
                                                           hint)

    def _ask_yes_no(self, question: str) -> bool:
        from PyQt5.QtWidgets import QMessageBox

        answer = QMessageBox.question(self.parent_widget, "Inverse relation", question,
                                      QMessageBox.Yes | QMessageBox.No, QMessageBox.Yes)
        return answer == QMessageBox.Yes

    def _inverse_of(self, relation_id: int) -> int | None:
        """The relation B -> A that is the inverse of A -> B, if there is one."""
        ann = self.doc.ann
        rel = ann.relation(relation_id)
        inv = self.labels.inverses.get(rel.predicate)
        found = ann.find_relation(rel.object_id, inv, rel.subject_id) if inv else None
        return found.id if found is not None else None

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
        ann = self.doc.ann
        if ann is None:
            return
        boxes = self.scene.selected_box_ids()
        # Relations of deleted boxes go with their boxes (one undo step), not on their own.
        rels = [r for r in self.scene.selected_relation_ids()
                if {ann.relations[r].subject_id, ann.relations[r].object_id}.isdisjoint(boxes)]
        if rels:
            self.delete_relations(rels)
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
        """Create A -> B (asking for the predicate if none given) and, with inverse completion
        on, B -> A with the inverse predicate, as one undo step."""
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
        commands = [cmd.AddRelation(self.doc, subject_id, predicate, object_id)]
        inverse = self.labels.inverses.get(predicate) if self.inverse_completion else None
        if inverse and ann.find_relation(object_id, inverse, subject_id) is None:
            commands.append(cmd.AddRelation(self.doc, object_id, inverse, subject_id))
        text = commands[0].text() + (" and its inverse" if len(commands) > 1 else "")
        if self.doc.read_only or not self.doc.push_all(text, commands):
            self.message.emit(f"Read-only: {self.doc.read_only_reason}")
            return None
        self.last_predicate = predicate
        if self.labels.add_predicate(predicate):
            self.labels_changed.emit()
        self.scene.clear_picks()
        self.message.emit(f"Created #{commands[0].relation_id}: {ann.boxes[subject_id].label} "
                          f"{predicate} {ann.boxes[object_id].label}"
                          + (f" (+ inverse #{commands[1].relation_id})" if len(commands) > 1
                             else ""))
        return commands[0].relation_id

    # ---- suggestions ----------------------------------------------------------------------
    def suggest(self) -> int:
        ann = self.doc.ann
        if ann is None or self.doc.read_only:
            return 0
        triples = suggest_missing(ann)
        self.scene.show_pending(triples)
        self.message.emit(f"{len(triples)} suggestion(s): Enter accepts all, click one to accept,"
                          " Shift+click to change, Esc discards" if triples
                          else "Every pair of boxes already has a relation")
        return len(triples)

    def accept_pending(self, subject_id: int, object_id: int, change: bool = False) -> None:
        entry = self.scene.pending.get((subject_id, object_id))
        if entry is None:
            return
        predicate = entry[1]
        if change:
            s, o = self.doc.ann.boxes[subject_id], self.doc.ann.boxes[object_id]
            predicate = self.ask("Predicate", self.labels.predicates, predicate,
                                 f"{s.label} #{s.id}  →  {o.label} #{o.id}")
            if not predicate:
                return
        self.doc.push(cmd.AddRelation(self.doc, subject_id, predicate, object_id))

    def accept_all_pending(self) -> int:
        pending = [(s, p, o) for (s, o), (_item, p) in self.scene.pending.items()]
        if not pending:
            return 0
        commands = [cmd.AddRelation(self.doc, s, p, o) for s, p, o in pending]
        self.doc.push_all(f"Accept {len(commands)} suggested relations", commands)
        self.message.emit(f"Accepted {len(commands)} suggested relations")
        return len(commands)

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
        commands = [cmd.SetPredicate(self.doc, relation_id, predicate)]
        inverse_id, new_inverse = self._inverse_of(relation_id), self.labels.inverses.get(predicate)
        if inverse_id is not None and new_inverse is not None:
            inv_rel = ann.relation(inverse_id)
            if ann.find_relation(inv_rel.subject_id, new_inverse, inv_rel.object_id) is None and \
                    self.confirm(f"Also change the inverse relation #{inverse_id} "
                                 f"('{inv_rel.predicate}') to '{new_inverse}'?"):
                commands.append(cmd.SetPredicate(self.doc, inverse_id, new_inverse))
        if not self.doc.read_only:
            self.doc.push_all(commands[0].text() + (" and its inverse" if len(commands) > 1
                                                    else ""), commands)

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
        if not relation_ids or self.doc.ann is None:
            return
        ids = list(relation_ids)
        inverses = [i for i in dict.fromkeys(self._inverse_of(r) for r in ids)
                    if i is not None and i not in ids]
        if inverses and self.confirm(f"Also delete the inverse relation(s) "
                                     f"{', '.join('#' + str(i) for i in inverses)}?"):
            ids += inverses
        self._push(cmd.DeleteRelations(self.doc, ids))

    # ---- image ----------------------------------------------------------------------------
    def toggle_verified(self) -> None:
        if self.doc.ann is not None:
            self._push(cmd.SetVerified(self.doc, not self.doc.ann.verified))
