"""Every edit as a QUndoCommand. Commands change the model, then tell the document's listeners
(``AnnotationDocument.announce``: per id, then the whole step at once).

Commands are built only after the edit was validated (``validate_*`` helpers raise ModelError), so
``redo`` never meets an invalid model and the stack never holds a half-applied step.
"""

from __future__ import annotations

from PyQt5.QtWidgets import QUndoCommand

from ..model import Box, ImageAnnotation, Relation
from .document import AnnotationDocument

Rect = tuple[int, int, int, int]


class _DocCommand(QUndoCommand):
    def __init__(self, doc: AnnotationDocument, text: str) -> None:
        super().__init__(text)
        self.doc = doc

    @property
    def ann(self) -> ImageAnnotation:
        assert self.doc.ann is not None
        return self.doc.ann


class AddBox(_DocCommand):
    def __init__(self, doc: AnnotationDocument, label: str, rect: Rect) -> None:
        super().__init__(doc, f"Create box '{label}'")
        self.label, self.rect = label, rect
        self.box_id: int | None = None

    def redo(self) -> None:
        box = self.ann.add_box(self.label, self.rect, box_id=self.box_id)
        self.box_id = box.id
        self.doc.announce(boxes=[box.id])

    def undo(self) -> None:
        assert self.box_id is not None
        self.ann.remove_box(self.box_id)
        self.doc.announce(boxes_removed=[self.box_id])


class SetBoxRect(_DocCommand):
    """Move, resize or nudge. Consecutive nudges of one box merge into one undo step."""

    MERGE_ID = 1001

    def __init__(self, doc: AnnotationDocument, box_id: int, new: Rect, text: str = "Move box",
                 mergeable: bool = False) -> None:
        super().__init__(doc, f"{text} #{box_id}")
        self.box_id, self.new = box_id, new
        self.old = doc.ann.box(box_id).rect if doc.ann else new
        self.mergeable = mergeable

    def id(self) -> int:
        return self.MERGE_ID if self.mergeable else -1

    def mergeWith(self, other: QUndoCommand | None) -> bool:  # noqa: N802 - Qt's name
        if not isinstance(other, SetBoxRect) or other.box_id != self.box_id or not other.mergeable:
            return False
        self.new = other.new
        return True

    def redo(self) -> None:
        self.ann.set_box_rect(self.box_id, self.new)
        self.doc.announce(boxes=[self.box_id])

    def undo(self) -> None:
        self.ann.set_box_rect(self.box_id, self.old)
        self.doc.announce(boxes=[self.box_id])


class RelabelBox(_DocCommand):
    def __init__(self, doc: AnnotationDocument, box_id: int, label: str) -> None:
        super().__init__(doc, f"Relabel box #{box_id} to '{label}'")
        self.box_id, self.new = box_id, label
        self.old = doc.ann.box(box_id).label if doc.ann else label

    def redo(self) -> None:
        self.ann.set_box_label(self.box_id, self.new)
        self.doc.announce(boxes=[self.box_id])

    def undo(self) -> None:
        self.ann.set_box_label(self.box_id, self.old)
        self.doc.announce(boxes=[self.box_id])


class DeleteBoxes(_DocCommand):
    """Deleting boxes deletes their relations in the same undo step."""

    def __init__(self, doc: AnnotationDocument, box_ids: list[int]) -> None:
        what = f"box #{box_ids[0]}" if len(box_ids) == 1 else f"{len(box_ids)} boxes"
        super().__init__(doc, f"Delete {what}")
        self.box_ids = list(box_ids)
        self.removed: list[tuple[Box, list[Relation]]] = []

    def redo(self) -> None:
        self.removed = [self.ann.remove_box(bid) for bid in self.box_ids]
        self.doc.announce(relations_removed=[r.id for _box, rels in self.removed for r in rels],
                          boxes_removed=self.box_ids)

    def undo(self) -> None:
        for box, _ in reversed(self.removed):
            self.ann.insert_box(box)
        for _, rels in self.removed:
            for rel in rels:
                self.ann.insert_relation(rel)
        self.ann.sort_by_id()
        self.doc.announce(boxes=[box.id for box, _rels in self.removed],
                          relations=[r.id for _box, rels in self.removed for r in rels])


class AddRelation(_DocCommand):
    def __init__(self, doc: AnnotationDocument, subject_id: int, predicate: str,
                 object_id: int) -> None:
        super().__init__(doc, f"Create relation #{subject_id} '{predicate}' #{object_id}")
        self.key = (subject_id, predicate, object_id)
        self.relation_id: int | None = None

    def redo(self) -> None:
        s, p, o = self.key
        rel = self.ann.add_relation(s, p, o, relation_id=self.relation_id)
        self.relation_id = rel.id
        self.doc.announce(relations=[rel.id])

    def undo(self) -> None:
        assert self.relation_id is not None
        self.ann.remove_relation(self.relation_id)
        self.doc.announce(relations_removed=[self.relation_id])


class AddRelations(_DocCommand):
    """Many relations as one command (G's suggestions accepted): the views hear of them in
    one ``changed``, not one per relation, and undo and redo are one step each."""

    def __init__(self, doc: AnnotationDocument, triples: list[tuple[int, str, int]],
                 text: str) -> None:
        super().__init__(doc, text)
        self.triples = list(triples)
        self.relation_ids: list[int] = []  # given on the first redo, kept for the next ones

    def redo(self) -> None:
        add = self.ann.add_relation
        ids: list[int | None] = list(self.relation_ids) or [None] * len(self.triples)
        self.relation_ids = [add(s, p, o, relation_id=rid).id
                             for (s, p, o), rid in zip(self.triples, ids, strict=True)]
        self.doc.announce(relations=self.relation_ids)

    def undo(self) -> None:
        for rid in reversed(self.relation_ids):
            self.ann.remove_relation(rid)
        self.doc.announce(relations_removed=self.relation_ids)


class DeleteRelations(_DocCommand):
    def __init__(self, doc: AnnotationDocument, relation_ids: list[int]) -> None:
        what = (f"relation #{relation_ids[0]}" if len(relation_ids) == 1
                else f"{len(relation_ids)} relations")
        super().__init__(doc, f"Delete {what}")
        self.relation_ids = list(relation_ids)
        self.removed: list[Relation] = []

    def redo(self) -> None:
        self.removed = [self.ann.remove_relation(rid) for rid in self.relation_ids]
        self.doc.announce(relations_removed=[rel.id for rel in self.removed])

    def undo(self) -> None:
        for rel in self.removed:
            self.ann.insert_relation(rel)
        self.ann.sort_by_id()
        self.doc.announce(relations=[rel.id for rel in self.removed])


class SetPredicate(_DocCommand):
    def __init__(self, doc: AnnotationDocument, relation_id: int, predicate: str) -> None:
        super().__init__(doc, f"Change relation #{relation_id} to '{predicate}'")
        self.relation_id, self.new = relation_id, predicate
        self.old = doc.ann.relation(relation_id).predicate if doc.ann else predicate

    def redo(self) -> None:
        self.ann.set_predicate(self.relation_id, self.new)
        self.doc.announce(relations=[self.relation_id])

    def undo(self) -> None:
        self.ann.set_predicate(self.relation_id, self.old)
        self.doc.announce(relations=[self.relation_id])


class ReverseRelation(_DocCommand):
    def __init__(self, doc: AnnotationDocument, relation_id: int) -> None:
        super().__init__(doc, f"Reverse relation #{relation_id}")
        self.relation_id = relation_id

    def redo(self) -> None:
        self.ann.reverse_relation(self.relation_id)
        self.doc.announce(relations=[self.relation_id])

    undo = redo  # reversing twice is the identity


class SetVerified(_DocCommand):
    def __init__(self, doc: AnnotationDocument, verified: bool) -> None:
        super().__init__(doc, "Verify image" if verified else "Unverify image")
        self.new = verified

    def redo(self) -> None:
        self.ann.verified = self.new
        self.doc.verified_changed.emit(self.new)

    def undo(self) -> None:
        self.ann.verified = not self.new
        self.doc.verified_changed.emit(not self.new)
