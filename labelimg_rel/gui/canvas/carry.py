"""Carry a frame's labels forward in a sequence: stepping with D onto a frame without labels
shows the frame just left's boxes as dashed pending boxes, and the relations suggested between
them as dashed pending arrows. Enter accepts them (one undo step); Space accepts, marks the frame
verified and steps on, so a frame whose scene did not change costs one key; Esc discards.
Nothing is written until accepted, and only what was drawn is: Space verifies a frame only when
every carried box and predicate was on screen.

The offer itself is the Qt-free :class:`~labelimg_rel.carried_boxes.CarriedBoxes`; this
component plans it, draws it and turns an acceptance into undo commands. What Space and Enter
mean is stated in the actions table, which asks the model whether anything is pending.
"""

from __future__ import annotations

from PyQt5.QtCore import QObject
from PyQt5.QtWidgets import QAction, QUndoCommand

from ...camera_session import CameraSession
from ...carried_boxes import CarriedBoxes, carried_rects, looks_like_sequence, plan_relations
from ...dataset import Dataset
from ...model import ImageAnnotation, LabelSet
from .. import commands as cmd
from ..document import AnnotationDocument
from ..editing import EditController
from ..reporting import Reporter
from ..settings import Preferences
from .carry_preview import CarryPreview
from .scene import AnnotationScene
from .view import CanvasView

__all__ = ["CarryForward", "looks_like_sequence"]


class CarryForward(QObject):
    """Offers, draws and accepts the carried boxes of ``model``; offers the Edit-menu toggle
    :attr:`action` for the window to place."""

    def __init__(self, model: CarriedBoxes, doc: AnnotationDocument, editor: EditController,
                 scene: AnnotationScene, view: CanvasView, camera: CameraSession,
                 labels: LabelSet, prefs: Preferences, report: Reporter,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.model, self.doc, self.editor, self.view = model, doc, editor, view
        self.camera, self.labels, self.report = camera, labels, report
        self.preview = CarryPreview(scene, view)
        self._sequence: tuple[list[str], bool] | None = None  # (listing, looks like frames)
        self.action = QAction("Carry Labels &Forward to Unlabelled Frames", self)
        self.action.setCheckable(True)
        self.action.setChecked(prefs.flag("carry_forward", True))
        self.action.toggled.connect(lambda on: prefs.set_flag("carry_forward", on))
        model.observe(self._redraw)
        doc.reset.connect(self.discard)  # a new image: what was offered belongs to the old
        for signal in (doc.box_changed, doc.box_removed, doc.relation_changed,
                       doc.relation_removed):
            signal.connect(self._document_changed)

    @property
    def pending(self) -> bool:
        return self.model.pending

    @property
    def boxes(self) -> list[tuple[str, tuple[int, int, int, int]]]:
        return self.model.boxes

    def enabled(self, dataset: Dataset | None) -> bool:
        if not self.action.isChecked() or dataset is None:
            return False
        if self._sequence is None or self._sequence[0] is not dataset.images:  # per listing,
            self._sequence = (dataset.images, looks_like_sequence(dataset.images))  # not D
        return self._sequence[1]

    # ---- offering -------------------------------------------------------------------------
    def offer(self, previous: ImageAnnotation | None, previous_name: str | None,
              dataset: Dataset | None) -> None:
        """After stepping forward: offer ``previous``'s boxes if this frame has no labels."""
        doc, ann, name = self.doc, self.doc.ann, self.doc.name or None
        if not self.enabled(dataset) or previous is None or ann is None or doc.read_only \
                or doc.source_path is not None or ann.boxes or not previous.boxes:
            return
        if dataset is not None and name and dataset.annotation_path(name):
            return  # a file appeared since the frame was read: never offered over a file
        boxes = carried_rects(previous, ann.width, ann.height,
                              self.camera.effector_for(previous_name),
                              self.camera.effector_for(name))
        ids, relations = plan_relations(ann, boxes, self.camera.effector_for(name), self.labels)
        self.model.set_offer(previous_name, boxes, ids, relations)
        self.report.message(f"{len(boxes)} boxes and {len(relations)} relations carried: "
                            "Space accept + next, Enter accept, Esc discard", 8000)

    def _document_changed(self, *_ids: object) -> None:
        """An edit while boxes are offered (a box drawn meanwhile): re-plan, so what is drawn
        stays what accepting would add."""
        ann = self.doc.ann
        if self.model.pending and ann is not None:
            self.model.replan(*plan_relations(ann, self.model.boxes,
                                              self.camera.effector_for(self.doc.name or None),
                                              self.labels))

    def _redraw(self) -> None:
        offer = self.model.offer
        if offer is None:
            self.preview.clear()
        else:
            self.preview.show(list(offer.boxes), offer.indexed_relations())

    # ---- answers --------------------------------------------------------------------------
    def accept(self, verify: bool = False) -> bool:
        """The boxes and relations drawn (and the verified flag) as one undo step."""
        doc = self.doc
        if not self.model.pending or doc.ann is None or doc.read_only:
            return False
        offer = self.model.take()
        assert offer is not None
        commands: list[QUndoCommand] = [cmd.AddBox(doc, label, rect)
                                            for label, rect in offer.boxes]
        commands += [cmd.AddRelation(doc, s, p, o) for s, p, o in offer.relations]
        if verify:
            commands.append(cmd.SetVerified(doc, True))
        if not self.editor.apply(f"Carry {len(offer.boxes)} boxes from {offer.source}",
                                 commands):
            return False
        self.report.message(f"Accepted {len(offer.boxes)} carried box(es) and "
                            f"{len(offer.relations)} relation(s)"
                            + ("" if verify else ", not verified"), 4000)
        return True

    def accept_seen(self) -> bool:
        """Space's part: accept; verified only when all of it was on screen. True when the
        frame was verified (the caller steps on); else the status bar says what was unseen."""
        unseen = self.unseen()
        if not self.accept(verify=unseen is None):
            return False
        if unseen is not None:
            self.report.message(f"Accepted, not verified: {unseen}", 8000)
        return unseen is None

    def unseen(self) -> str | None:
        """Why the offer was not all on screen (a box outside the view, a plate with no
        room), or None: Space then accepts without marking the frame verified."""
        view, viewport = self.view, self.view.viewport()
        assert viewport is not None
        shown = view.mapToScene(viewport.rect()).boundingRect()
        outside = sum(1 for r in self.preview.box_rects() if not shown.contains(r))
        if outside:
            return f"{outside} carried box(es) outside the view (Ctrl+F fits)"
        hidden = len(self.model.relations) - len(self.preview.shown_relations())
        return f"{hidden} carried predicate(s) had no room on screen" if hidden else None

    def discard(self) -> None:
        self.model.drop()
