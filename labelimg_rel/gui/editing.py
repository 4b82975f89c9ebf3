"""User intents on the open image turned into validated undo commands.

The window, the canvas keys and the panels all call these, so "create a relation" means the same
thing whether it came from R, a predicate button, a number key or a right drag.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from PyQt5.QtCore import QObject, QRect, QRectF, pyqtSignal
from PyQt5.QtWidgets import QUndoCommand, QWidget

from ..effector import suggest_with_effector
from ..errors import ModelError
from ..limits import window_suggestion_refusal
from ..model import LabelSet
from ..spatial import predicate_between, suggestion_note
from ..view_state import Suggestions
from . import commands as cmd
from .canvas.scene import AnnotationScene
from .dialogs import ask_choice, ask_yes_no
from .document import AnnotationDocument, Change

DUPLICATE_OFFSET = 10


class NudgeBoxes(QUndoCommand):
    """Nudge several boxes as one undo step; further nudges of the same boxes merge into it."""

    MERGE_ID = 1002

    def __init__(self, doc: AnnotationDocument, moves: dict[int, tuple[tuple, tuple]]) -> None:
        super().__init__(f"Nudge {len(moves)} boxes")
        self.doc, self.moves = doc, dict(moves)  # box id -> (old rect, new rect)

    def id(self) -> int:
        return self.MERGE_ID

    def mergeWith(self, other: QUndoCommand | None) -> bool:  # noqa: N802 - Qt's name
        if not isinstance(other, NudgeBoxes) or other.moves.keys() != self.moves.keys():
            return False
        for bid, (_old, new) in other.moves.items():
            self.moves[bid] = (self.moves[bid][0], new)
        return True

    def _apply(self, which: int) -> None:
        ann = self.doc.ann
        assert ann is not None  # pushed on the open image's stack only
        for bid, rects in self.moves.items():
            ann.set_box_rect(bid, rects[which])
        self.doc.announce(boxes=list(self.moves))

    def redo(self) -> None:
        self._apply(1)

    def undo(self) -> None:
        self._apply(0)


class EditController(QObject):
    message = pyqtSignal(str)
    labels_changed = pyqtSignal()

    def __init__(self, doc: AnnotationDocument, scene: AnnotationScene | None, labels: LabelSet,
                 parent_widget: QWidget | None, suggestions: Suggestions | None = None) -> None:
        super().__init__(parent_widget)
        self.doc, self.scene, self.labels = doc, scene, labels
        self.suggestions = suggestions if suggestions is not None else Suggestions()
        # A suggestion lasts until its pair gets a relation, a box of it changes, or the
        # image changes; the controller keeps that true so no view has to.
        doc.reset.connect(self.suggestions.clear)
        doc.changed.connect(self._doc_changed)  # one pass per command step, however big
        self.parent_widget = parent_widget
        # The end effector's pixel in the open image, when a camera and poses are known
        # (set by the camera overlay); G then places the robot there.
        self.effector: Callable[[], tuple[float, float] | None] | None = None
        if scene is not None:  # the controller's own logic is tested without a canvas
            scene.edit_box_rect = self.edit_box_rect
        self.last_label: str | None = labels.classes[0] if labels.classes else None
        self.last_predicate: str | None = None
        self.inverse_completion = True
        self.confirm: Callable[[str], bool] = self._ask_yes_no
        # Where the next picker must not go (the box being labelled, on the screen).
        self.avoid: QRect | None = None
        # Replaceable so tests and scripted use can answer without a modal dialog.
        self.ask: Callable[[str, list[str], str | None, str], str | None] = \
            lambda title, items, current, hint: ask_choice(parent_widget, title, items, current,
                                                           hint, self.avoid)

    def _doc_changed(self, change: Change) -> None:
        self.suggestions.discard_boxes((*change.boxes_removed, *change.boxes))
        rels = self.doc.ann.relations if self.doc.ann is not None else {}
        self.suggestions.discard_pairs((rels[r].subject_id, rels[r].object_id)
                                       for r in change.relations if r in rels)

    def _screen_rect(self, rects: list[QRectF]) -> QRect | None:
        """``rects`` (scene) in global screen pixels, united: the area a dialog must leave."""
        views = self.scene.views() if self.scene is not None else []
        if not views or not rects:
            return None
        view, out = views[0], None
        port = view.viewport()
        assert port is not None  # a view always has its viewport
        for r in rects:
            b = view.mapFromScene(r).boundingRect()
            g = QRect(port.mapToGlobal(b.topLeft()), b.size())
            out = g if out is None else out.united(g)
        return out

    def _avoid_boxes(self, box_ids: list[int]) -> None:
        if self.scene is None:
            return
        self.avoid = self._screen_rect([self.scene.boxes[b].scene_rect_now()
                                        for b in box_ids if b in self.scene.boxes])

    def _canvas(self) -> AnnotationScene:
        """The canvas, for the intents that act on its selection and picks (the window always
        gives one; only the controller's own tests run without)."""
        assert self.scene is not None
        return self.scene

    def _ask_yes_no(self, question: str) -> bool:
        return ask_yes_no(self.parent_widget, "Inverse relation", question, self.avoid)

    def _inverse_of(self, relation_id: int) -> int | None:
        """The relation B -> A that is the inverse of A -> B, if there is one."""
        ann = self.doc.ann
        assert ann is not None  # asked about a relation of the open image
        rel = ann.relation(relation_id)
        inv = self.labels.inverses.get(rel.predicate)
        found = ann.find_relation(rel.object_id, inv, rel.subject_id) if inv else None
        return found.id if found is not None else None

    def apply(self, text: str, commands: Sequence[QUndoCommand]) -> bool:
        """The one way an edit reaches the document: refused (and said so, once) on a
        read-only image or without one; several commands become one undo step."""
        if not commands or not self.editable():
            return False
        return self.doc.push_all(text, commands)

    def editable(self) -> bool:
        """Checked before asking the user anything (a label, a predicate), so a read-only image
        refuses at once, with the same message as ``apply``."""
        if self.doc.ann is None:
            return False
        if self.doc.read_only:
            self.message.emit(f"Read-only: {self.doc.read_only_reason}")
            return False
        return True

    def _push(self, command: QUndoCommand) -> bool:
        return self.apply(command.text(), [command])

    def edit_box_rect(self, box_id: int, rect: tuple[int, int, int, int], text: str) -> bool:
        """A move or resize the canvas finished (its intent); False snaps the box back."""
        return self._push(cmd.SetBoxRect(self.doc, box_id, rect, text))

    def _remember_label(self, label: str) -> None:
        self.last_label = label
        if self.labels.add_class(label):
            self.labels_changed.emit()

    # ---- boxes ----------------------------------------------------------------------------
    def create_box(self, rect: tuple[float, float, float, float]) -> int | None:
        if not self.editable():
            return None
        x1, y1, x2, y2 = rect
        self.avoid = self._screen_rect([QRectF(x1, y1, x2 - x1, y2 - y1)])
        label = self.ask("Box label", self.labels.classes, self.last_label, "")
        if not label:
            self.message.emit("No box made (label dialog cancelled)")
            return None
        self._remember_label(label)
        command = cmd.AddBox(self.doc, label, (round(x1), round(y1), round(x2), round(y2)))
        self._push(command)
        self._canvas().select_only([command.box_id] if command.box_id else [])
        if command.box_id:
            self.message.emit(f"Created box #{command.box_id} ({label})")
        return command.box_id

    def relabel(self, box_id: int) -> None:
        ann = self.doc.ann
        if ann is None or box_id not in ann.boxes:
            return
        self._avoid_boxes([box_id])
        label = self.ask("Change label", self.labels.classes, ann.boxes[box_id].label, "")
        if label and label != ann.boxes[box_id].label:
            self._remember_label(label)
            self._push(cmd.RelabelBox(self.doc, box_id, label))

    def delete_selected(self) -> None:
        ann = self.doc.ann
        if ann is None:
            return
        canvas = self._canvas()
        boxes = canvas.selected_box_ids()
        # Relations of deleted boxes go with their boxes (one undo step), not on their own.
        rels = [r for r in canvas.selected_relation_ids()
                if {ann.relations[r].subject_id, ann.relations[r].object_id}.isdisjoint(boxes)]
        if rels:
            self.delete_relations(rels)
        if boxes:
            going = sum(1 for r in ann.relations.values()
                        if r.subject_id in boxes or r.object_id in boxes)
            if not self._push(cmd.DeleteBoxes(self.doc, boxes)):
                return
            # Said, as a big frame hides what went (and that relations went with the boxes).
            what = _count(len(boxes), "box", "boxes")
            if going:
                what += f" and {_count(going, 'relation', 'relations')}"
            self.message.emit(f"Deleted {what} (Ctrl+Z brings them back)")

    def duplicate_selected(self) -> None:
        ann = self.doc.ann
        if ann is None:
            return
        commands = []
        for bid in self._canvas().selected_box_ids():
            box = ann.boxes[bid]
            d = DUPLICATE_OFFSET
            x1, y1, x2, y2 = box.rect
            if x2 + d > ann.width or y2 + d > ann.height:
                d = -d
            commands.append(cmd.AddBox(self.doc, box.label, (x1 + d, y1 + d, x2 + d, y2 + d)))
        if not commands:
            return
        # Several boxes: one undo step, as the user made one gesture.
        if self.apply(f"Duplicate {len(commands)} boxes", commands):
            self._canvas().select_only([c.box_id for c in commands if c.box_id])

    def nudge_selected(self, dx: int, dy: int) -> None:
        ann = self.doc.ann
        if ann is None:
            return
        boxes = self._canvas().selected_box_ids()
        # The whole selection moves by one step, so no box leaves the image and none lags.
        if not boxes:
            return
        rects = [ann.boxes[bid].rect for bid in boxes]
        dx_ok = min(max(dx, max(-r[0] for r in rects)), min(ann.width - r[2] for r in rects))
        dy_ok = min(max(dy, max(-r[1] for r in rects)), min(ann.height - r[3] for r in rects))
        if not (dx_ok or dy_ok):
            return
        moves = {}
        for bid in boxes:
            x1, y1, x2, y2 = ann.boxes[bid].rect
            moves[bid] = ((x1, y1, x2, y2), (x1 + dx_ok, y1 + dy_ok, x2 + dx_ok, y2 + dy_ok))
        if len(moves) == 1:
            [(bid, (_old, new))] = moves.items()
            self._push(cmd.SetBoxRect(self.doc, bid, new, "Nudge box", mergeable=True))
        else:
            self._push(NudgeBoxes(self.doc, moves))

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
            # The layout's answer for this pair first: mostly right, so Enter accepts it.
            self._avoid_boxes([subject_id, object_id])
            predicate = self.ask("Predicate", self.labels.predicates,
                                 predicate_between(s, o) or self.last_predicate,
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
        if not self.apply(text, commands):
            return None
        self.last_predicate = predicate
        if self.labels.add_predicate(predicate):
            self.labels_changed.emit()
        self._canvas().clear_picks()
        self.message.emit(f"Created #{commands[0].relation_id}: {ann.boxes[subject_id].label} "
                          f"{predicate} {ann.boxes[object_id].label}"
                          + (f" (+ inverse #{commands[1].relation_id})" if len(commands) > 1
                             else ""))
        return commands[0].relation_id

    # ---- suggestions ----------------------------------------------------------------------
    def suggest(self) -> int:
        ann = self.doc.ann
        if ann is None or not self.editable():
            return 0
        n = len(ann.boxes)
        refusal = window_suggestion_refusal(n, n * (n - 1) - len(ann.related_pairs()))
        if refusal:
            self.message.emit(refusal)
            return 0
        triples = suggest_with_effector(ann, effector=self.effector() if self.effector else None,
                                        labels=self.labels)
        self.suggestions.replace(triples)
        if triples and self.scene is not None:
            self.scene.clear_focus()  # the box drawn last must not dim the suggestions
        self.message.emit(f"{len(triples)} suggestion(s): Enter accepts all, click one to accept,"
                          " Shift+click to change, Esc discards" if triples
                          else suggestion_note(self.labels)
                          or "Every pair of boxes already has a relation")
        return len(triples)

    def accept_pending(self, subject_id: int, object_id: int, change: bool = False) -> None:
        predicate = self.suggestions.predicate(subject_id, object_id)
        if predicate is None:
            return
        if change:
            ann = self.doc.ann
            assert ann is not None  # suggestions are cleared with the image
            s, o = ann.boxes[subject_id], ann.boxes[object_id]
            self._avoid_boxes([subject_id, object_id])
            predicate = self.ask("Predicate", self.labels.predicates, predicate,
                                 f"{s.label} #{s.id}  →  {o.label} #{o.id}")
            if not predicate:
                return
        if self._push(cmd.AddRelation(self.doc, subject_id, predicate, object_id)):
            left = len(self.suggestions)
            self.message.emit(f"Accepted {predicate}; {left} suggestion(s) left: Enter accepts "
                              "all, Esc discards" if left else f"Accepted {predicate}; no "
                              "suggestions left")

    def accept_all_pending(self) -> int:
        pending = self.suggestions.triples()
        if not pending:
            return 0
        # One command, so the views hear of the whole step at once (dense frames).
        text = f"Accept {len(pending)} suggested relations"
        if not self.apply(text, [cmd.AddRelations(self.doc, pending, text)]):
            return 0
        self.message.emit(f"Accepted {len(pending)} suggested relations")
        return len(pending)

    def relate_picked(self, predicate: str | None = None) -> int | None:
        """Relate the picked pair; with a relation selected, change that one instead (a second
        relation between the same pair would contradict it)."""
        canvas = self._canvas()
        selected = canvas.selected_relation_ids()
        if selected and self.doc.ann is not None:
            return self.change_selected(selected, predicate)
        pair = canvas.pair()
        if pair is None:
            self.message.emit("Pick a subject box, then an object box")
            return None
        return self.create_relation(pair[0], pair[1], predicate)

    def change_selected(self, relation_ids: list[int], predicate: str | None = None
                        ) -> int | None:
        """Give the selected relations ``predicate`` (asked for, current one preselected)."""
        ann = self.doc.ann
        if ann is None:
            return None
        first = ann.relations.get(relation_ids[0])
        if first is None:
            return None
        if predicate is None:
            s, o = ann.boxes[first.subject_id], ann.boxes[first.object_id]
            self._avoid_boxes([first.subject_id, first.object_id])
            predicate = self.ask("Change predicate", self.labels.predicates, first.predicate,
                                 f"{s.label} #{s.id}  →  {o.label} #{o.id}")
            if not predicate:
                return None
        for rid in relation_ids:
            if rid in ann.relations:
                self.set_predicate(rid, predicate)
        self.message.emit(f"Relation #{first.id} is now '{ann.relations[first.id].predicate}'"
                          if first.id in ann.relations else "")
        return first.id

    def relate_picked_number(self, n: int) -> None:
        if 1 <= n <= len(self.labels.predicates):
            self.relate_picked(self.labels.predicates[n - 1])

    def set_predicate(self, relation_id: int, predicate: str, inverse: bool | None = None
                      ) -> list[int]:
        """Change one relation's predicate; its inverse relation (B -> A) follows as one undo
        step: when ``inverse`` is None (the canvas), asked with inverse completion on, left
        alone with it off; at once when True (the matrix with inverse completion on: the mirror
        cell is created if it is empty); never when False.
        Returns the ids of the relations changed or made (empty: nothing done)."""
        ann = self.doc.ann
        if ann is None or ann.relation(relation_id).predicate == predicate:
            return []
        rel = ann.relation(relation_id)
        try:
            ann.check_relation(rel.subject_id, predicate, rel.object_id, ignore_id=rel.id)
        except ModelError as exc:
            self.message.emit(f"Not changed: {exc}")
            return []
        if self.labels.add_predicate(predicate):
            self.labels_changed.emit()
        if inverse is None and not self.inverse_completion:
            inverse = False
        commands: list[QUndoCommand] = [cmd.SetPredicate(self.doc, relation_id, predicate)]
        inverse_id, new_inverse = self._inverse_of(relation_id), self.labels.inverses.get(predicate)
        if inverse_id is not None and new_inverse is not None and inverse is not False:
            inv_rel = ann.relation(inverse_id)
            self._avoid_boxes([rel.subject_id, rel.object_id])
            if ann.find_relation(inv_rel.subject_id, new_inverse, inv_rel.object_id) is None and \
                    (inverse or self.confirm(f"Also change the inverse relation #{inverse_id} "
                                             f"('{inv_rel.predicate}') to '{new_inverse}'?")):
                commands.append(cmd.SetPredicate(self.doc, inverse_id, new_inverse))
        elif inverse and new_inverse is not None and not any(
                (r.subject_id, r.object_id) == (rel.object_id, rel.subject_id)
                for r in ann.relations.values()):
            commands.append(cmd.AddRelation(self.doc, rel.object_id, new_inverse,
                                            rel.subject_id))
        if not self.apply(commands[0].text() + (" and its inverse" if len(commands) > 1 else ""),
                          commands):
            return []
        done = [relation_id]
        for c in commands[1:]:  # the inverse changed (it has inverse_id), or the one made
            made = c.relation_id if isinstance(c, cmd.AddRelation) else inverse_id
            if made is not None:
                done.append(made)
        return done

    def reverse(self, relation_ids: list[int]) -> None:
        ann = self.doc.ann
        if ann is None:
            return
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
        rels = [self.doc.ann.relations[r] for r in ids if r in self.doc.ann.relations]
        self._avoid_boxes(sorted({b for rel in rels for b in (rel.subject_id, rel.object_id)}))
        if inverses and self.confirm(f"Also delete the inverse relation(s) "
                                     f"{', '.join('#' + str(i) for i in inverses)}?"):
            ids += inverses
        if self._push(cmd.DeleteRelations(self.doc, ids)):
                self.message.emit(f"Deleted {_count(len(ids), 'relation', 'relations')} "
                                  "(Ctrl+Z brings them back)")

    # ---- image ----------------------------------------------------------------------------
    def toggle_verified(self) -> None:
        if self.doc.ann is not None:
            if self._push(cmd.SetVerified(self.doc, not self.doc.ann.verified)):
                self.message.emit("Marked verified (Space again takes the mark off)"
                                  if self.doc.ann.verified else "Verified mark taken off")


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"
