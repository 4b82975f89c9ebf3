"""Carry a frame's labels forward in a sequence: stepping with D onto a frame without labels
shows the frame just left's boxes as dashed pending boxes, and the relations suggested between
them as dashed pending arrows. Enter accepts them (one undo step); Space accepts, marks the frame
verified and steps on, so a frame whose scene did not change costs one key; Esc discards.
Nothing is written until accepted, and only what was drawn is: Space verifies a frame only when
every carried box and predicate was on screen.
"""

from __future__ import annotations

import os
import re
from typing import TYPE_CHECKING

from PyQt5.QtWidgets import QAction

from ...effector import DEFAULT_ROBOT_LABEL, follow_effector, suggest_with_effector
from ...model import ImageAnnotation
from ...propagate import propagated_note
from .. import commands as cmd
from .carry_preview import CarryPreview

if TYPE_CHECKING:
    from ..main_window import MainWindow

_FRAME_NAME = re.compile(r"\d+([._]\d+)?$")  # stamps (ns, secs.frac, secs_nsecs) or frame_0042


def looks_like_sequence(names: list[str]) -> bool:
    """Frame folders (names are stamps or numbered frames) get carry-forward by default."""
    stems = [os.path.splitext(n)[0] for n in names[:50]]
    return bool(stems) and sum(bool(_FRAME_NAME.search(s)) for s in stems) >= 0.9 * len(stems)


class CarryForward:
    def __init__(self, w: MainWindow) -> None:
        self.w = w
        self.boxes: list[tuple[str, tuple[int, int, int, int]]] = []
        self.source: str | None = None
        # The relations drawn between the carried boxes, by the ids the boxes get when added.
        self.relations: list[tuple[int, str, int]] = []
        self._sequence: tuple[list[str], bool] | None = None  # (listing, looks like frames)
        self.preview = CarryPreview(w.scene, w.view)
        self.action = QAction("Carry Labels &Forward to Unlabelled Frames", w, checkable=True)
        self.action.setChecked(w.prefs.flag("carry_forward", True))
        self.action.toggled.connect(lambda on: w.prefs.set_flag("carry_forward", on))
        w.doc.reset.connect(self.discard)  # a new image: what was offered belongs to the old
        for signal in (w.doc.box_changed, w.doc.box_removed, w.doc.relation_changed,
                       w.doc.relation_removed):
            signal.connect(self._document_changed)

    @property
    def pending(self) -> bool:
        return bool(self.boxes)

    def enabled(self) -> bool:
        ds = self.w.dataset
        if not self.action.isChecked() or ds is None:
            return False
        if self._sequence is None or self._sequence[0] is not ds.images:  # once per listing
            self._sequence = (ds.images, looks_like_sequence(ds.images))
        return self._sequence[1]

    # ---- offering -------------------------------------------------------------------------
    def offer(self, previous: ImageAnnotation | None, previous_name: str | None) -> None:
        """After stepping forward: offer ``previous``'s boxes if this frame has no labels."""
        ann, doc, ds = self.w.doc.ann, self.w.doc, self.w.dataset
        if not self.enabled() or previous is None or ann is None or doc.read_only \
                or doc.source_path is not None or ann.boxes or not previous.boxes:
            return
        if ds is not None and self.w.current and ds.annotation_path(self.w.current):
            return  # a file appeared since the frame was read: never offered over a file
        self.source = previous_name
        self.boxes = [(b.label, b.rect) for b in previous.boxes.values()]
        self._follow_the_robot(previous_name)
        self._plan()
        self.w.statusBar().showMessage(f"{len(self.boxes)} boxes and {len(self.relations)} "
                                       "relations carried: Space accept + next, Enter accept, "
                                       "Esc discard", 8000)

    def _plan(self) -> None:
        """Suggest the relations between the carried boxes and draw both: what is drawn is
        exactly what accepting adds. The boxes are added to a copy of the document: AddBox
        gives the same ids on the document itself (same order, same next-id rule)."""
        preview = self.w.doc.ann.copy()
        index = {preview.add_box(label, rect).id: k for k, (label, rect) in enumerate(self.boxes)}
        camera = getattr(self.w, "camera", None)
        effector = camera.effector_for(self.w.current) if camera is not None else None
        self.relations = [(s, p, o) for s, p, o in
                          suggest_with_effector(preview, effector=effector, labels=self.w.labels)
                          if s in index and o in index]
        self.preview.show(self.boxes, [(index[s], p, index[o]) for s, p, o in self.relations])

    def _document_changed(self, *_ids: object) -> None:
        """An edit while boxes are offered (a box drawn meanwhile): re-plan, so what is drawn
        stays what accepting would add."""
        if self.pending and self.w.doc.ann is not None:
            self._plan()

    def _follow_the_robot(self, previous_name: str | None) -> None:
        """With a camera and poses, the robot box follows its end effector between the two
        frames (effector.follow_effector); without, it stays where it was."""
        camera, ann = getattr(self.w, "camera", None), self.w.doc.ann
        if camera is None or ann is None:
            return
        there, here = camera.effector_for(previous_name), camera.effector_for(self.w.current)
        if there is None or here is None:
            return
        self.boxes = [(label, follow_effector(rect, there, here, ann.width, ann.height)
                       if label == DEFAULT_ROBOT_LABEL else rect) for label, rect in self.boxes]

    # ---- answers --------------------------------------------------------------------------
    def accept(self, verify: bool = False) -> bool:
        """The boxes and relations drawn (and the verified flag) as one undo step."""
        doc = self.w.doc
        if not self.pending or doc.ann is None or doc.read_only:
            return False
        boxes, relations, source = self.boxes, self.relations, self.source
        self.discard()
        commands = [cmd.AddBox(doc, label, rect) for label, rect in boxes]
        commands += [cmd.AddRelation(doc, s, p, o) for s, p, o in relations]
        if verify:
            commands.append(cmd.SetVerified(doc, True))
        if not self.w.editor.apply(f"Carry {len(boxes)} boxes from {source}", commands):
            return False
        self.w.statusBar().showMessage(f"Accepted {len(boxes)} carried box(es) and "
                                       f"{len(relations)} relation(s)"
                                       + ("" if verify else ", not verified"), 4000)
        return True

    def unseen(self) -> str | None:
        """Why the offer was not all on screen (a box outside the view, a plate with no
        room), or None: Space then accepts without marking the frame verified."""
        view = self.w.view
        shown = view.mapToScene(view.viewport().rect()).boundingRect()
        outside = sum(1 for r in self.preview.box_rects() if not shown.contains(r))
        if outside:
            return f"{outside} carried box(es) outside the view (Ctrl+F fits)"
        hidden = len(self.relations) - len(self.preview.shown_relations())
        return f"{hidden} carried predicate(s) had no room on screen" if hidden else None

    def discard(self) -> None:
        self.boxes, self.relations, self.source = [], [], None
        self.preview.clear()

    # ---- keys -----------------------------------------------------------------------------
    def enter(self) -> None:
        if not self.accept():
            self.w.editor.accept_all_pending()

    def space(self) -> None:
        """Pending carry: accept, verify, next; with part of it not on screen, accept only
        (unverified, the frame stays, the status bar says why). A propagated, unverified
        frame: verify, next. Otherwise Space toggles verified, as in LabelImg."""
        ann = self.w.doc.ann
        if self.pending:
            unseen = self.unseen()
            if self.accept(verify=unseen is None):
                if unseen is None:
                    self.w.step(1)
                else:
                    self.w.statusBar().showMessage(f"Accepted, not verified: {unseen}", 8000)
            return
        if ann is not None and not ann.verified and propagated_note(ann) is not None:
            self.w.editor.toggle_verified()
            self.w.step(1)
            return
        self.w.editor.toggle_verified()


def install(w: MainWindow) -> CarryForward:
    """Create the controller, its Edit-menu toggle, and route Space and Enter through it."""
    carry = CarryForward(w)
    w.acts.menu("edit").addAction(carry.action)
    w.acts.carry = carry.action
    w.acts.verify.triggered.disconnect()
    w.acts.verify.triggered.connect(carry.space)
    return carry
