"""Carry a frame's labels forward in a sequence: stepping with D onto a frame without labels
shows the frame just left's boxes as dashed pending boxes. Enter accepts them with the suggested
relations (one undo step); Space accepts, marks the frame verified and steps on, so a frame whose
scene did not change costs one key; Esc discards. Nothing is written until accepted.
"""

from __future__ import annotations

import os
import re
from typing import TYPE_CHECKING

from PyQt5.QtCore import QRectF, Qt
from PyQt5.QtGui import QBrush, QColor, QPen, QTransform
from PyQt5.QtWidgets import QAction, QGraphicsRectItem, QGraphicsSimpleTextItem

from ...effector import DEFAULT_ROBOT_LABEL, suggest_with_effector
from ...model import ImageAnnotation
from ...propagate import propagated_note
from .. import commands as cmd

if TYPE_CHECKING:
    from ..main_window import MainWindow

PENDING_COLOUR = QColor(0, 150, 60)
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
        self.items: list[QGraphicsRectItem] = []
        self.action = QAction("Carry Labels &Forward to Unlabelled Frames", w, checkable=True)
        self.action.setChecked(w.prefs.flag("carry_forward", True))
        self.action.toggled.connect(lambda on: w.prefs.set_flag("carry_forward", on))
        w.doc.reset.connect(self.discard)  # a new image: what was offered belongs to the old

    @property
    def pending(self) -> bool:
        return bool(self.boxes)

    def enabled(self) -> bool:
        ds = self.w.dataset
        return self.action.isChecked() and ds is not None and looks_like_sequence(ds.images)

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
        pen = QPen(PENDING_COLOUR, 2, Qt.DashLine)
        pen.setCosmetic(True)
        for label, (x1, y1, x2, y2) in self.boxes:
            item = QGraphicsRectItem(QRectF(x1, y1, x2 - x1, y2 - y1))
            item.setPen(pen)
            item.setBrush(QBrush(QColor(0, 150, 60, 30)))
            item.setZValue(50)
            text = QGraphicsSimpleTextItem(label + " ?", item)
            text.setBrush(QBrush(QColor(255, 255, 255)))
            text.setFlag(QGraphicsSimpleTextItem.ItemIgnoresTransformations)
            text.setPos(x1, y1)
            text.setTransform(QTransform.fromTranslate(2, -18))  # above the box, in screen px
            plate = QGraphicsRectItem(text.boundingRect().adjusted(-2, -1, 2, 1), text)
            plate.setBrush(QBrush(PENDING_COLOUR))
            plate.setPen(QPen(Qt.NoPen))
            plate.setFlag(QGraphicsRectItem.ItemStacksBehindParent)
            self.w.scene.addItem(item)
            self.items.append(item)
        self.w.statusBar().showMessage(f"{len(self.boxes)} boxes carried: Space accept + next, "
                                       "Enter accept, Esc discard", 8000)

    def _follow_the_robot(self, previous_name: str | None) -> None:
        """With a camera and poses, the robot box moves by its end effector's displacement
        between the two frames (kept inside the image); without, it stays where it was."""
        camera, ann = getattr(self.w, "camera", None), self.w.doc.ann
        if camera is None or ann is None:
            return
        there, here = camera.effector_for(previous_name), camera.effector_for(self.w.current)
        if there is None or here is None:
            return
        dx, dy = here[0] - there[0], here[1] - there[1]
        moved = []
        for label, (x1, y1, x2, y2) in self.boxes:
            if label == DEFAULT_ROBOT_LABEL:
                ddx = int(round(min(max(dx, -x1), ann.width - x2)))
                ddy = int(round(min(max(dy, -y1), ann.height - y2)))
                moved.append((label, (x1 + ddx, y1 + ddy, x2 + ddx, y2 + ddy)))
            else:
                moved.append((label, (x1, y1, x2, y2)))
        self.boxes = moved

    # ---- answers --------------------------------------------------------------------------
    def accept(self, verify: bool = False) -> bool:
        """Boxes, their suggested relations (and the verified flag) as one undo step."""
        doc = self.w.doc
        if not self.pending or doc.ann is None or doc.read_only:
            return False
        boxes, source = self.boxes, self.source
        self.discard()
        # The relations are suggested on a copy holding the carried boxes: AddBox gives the
        # same ids on the document (same order, same next-id rule), so all goes in one step.
        preview = doc.ann.copy()
        for label, rect in boxes:
            preview.add_box(label, rect)
        camera = getattr(self.w, "camera", None)
        effector = camera.effector_for(self.w.current) if camera is not None else None
        commands = [cmd.AddBox(doc, label, rect) for label, rect in boxes]
        commands += [cmd.AddRelation(doc, s, p, o) for s, p, o in
                     suggest_with_effector(preview, effector=effector, labels=self.w.labels)]
        if verify:
            commands.append(cmd.SetVerified(doc, True))
        if not self.w.editor.apply(f"Carry {len(boxes)} boxes from {source}", commands):
            return False
        self.w.statusBar().showMessage(f"Accepted {len(boxes)} carried box(es) and "
                                       f"{len(doc.ann.relations)} relation(s)", 4000)
        return True

    def discard(self) -> None:
        self.boxes, self.source = [], None
        for item in self.items:
            if item.scene() is not None:
                item.scene().removeItem(item)
        self.items = []

    # ---- keys -----------------------------------------------------------------------------
    def enter(self) -> None:
        if not self.accept():
            self.w.editor.accept_all_pending()

    def space(self) -> None:
        """Pending carry: accept, verify, next. A propagated, unverified frame: verify, next.
        Otherwise Space toggles verified, as in LabelImg."""
        ann = self.w.doc.ann
        if self.pending:
            if self.accept(verify=True):
                self.w.step(1)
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
