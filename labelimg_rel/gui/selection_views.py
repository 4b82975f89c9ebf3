"""The panels that show the selection follow the selection model (``labelimg_rel/selection.py``)
and put what the user picks in them into it; the canvas follows the model through
``model_bindings.bind_scene_selection``. So a box clicked in the Objects list, a row picked in
the Predicates table or an issue picked in the Issues dock is selected everywhere at once.
"""

from __future__ import annotations

from ..selection import Selection
from .canvas.scene import AnnotationScene
from .document import AnnotationDocument
from .panels.issues_panel import IssuesPanel
from .panels.objects_panel import ObjectsPanel
from .panels.relations_panel import RelationsPanel


class SelectionViews:
    def __init__(self, selection: Selection, doc: AnnotationDocument, scene: AnnotationScene,
                 relations: RelationsPanel, objects: ObjectsPanel, issues: IssuesPanel) -> None:
        self.selection, self.doc, self.scene = selection, doc, scene
        self.relations, self.objects = relations, objects
        scene.picks_changed.connect(self.update_pair)
        selection.observe(self._changed)
        issues.issue_selected.connect(self._issue_picked)
        relations.relations_selected.connect(self.relations_picked)
        objects.box_clicked.connect(self._box_picked)

    def update_pair(self) -> None:
        """The Predicates dock's header: the picked pair and the selected relations."""
        self.relations.show_pair(self.doc.ann, self.scene.picks, self.scene.pair(),
                                 self.selection.relations)

    def _changed(self) -> None:
        boxes, rels = self.selection.boxes, self.selection.relations
        rp = self.relations
        if boxes or not rels:  # a selected relation keeps the box filter it was picked from
            rp.set_focus_boxes(set(boxes))
        rp.follow_selection(set(boxes), bool(boxes or rels))
        rp.select_ids(rels, emit=False)
        self.objects.select(boxes)
        self.update_pair()

    def relations_picked(self, relation_ids: list[int]) -> None:
        """Rows picked in a relation list: those relations, and one's ends as the pair."""
        self.selection.set(relations=relation_ids)
        ann = self.doc.ann
        if ann is not None and len(relation_ids) == 1 and relation_ids[0] in ann.relations:
            rel = ann.relations[relation_ids[0]]
            self.scene.set_picks([rel.subject_id, rel.object_id])

    def _issue_picked(self, relation_ids: list[int], box_ids: list[int]) -> None:
        self.selection.set([] if relation_ids else box_ids, relation_ids)
        self.relations.select_ids(relation_ids, emit=False)

    def _box_picked(self, box_id: int) -> None:
        self.selection.set([box_id])
