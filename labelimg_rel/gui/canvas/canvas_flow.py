"""Keyboard flow around the canvas: the canvas keeps the keys, panels follow the selection.

Found by trying the window as a new user would: a click on a dock's button used to move the
keyboard focus into a text field, so the next D or W was typed into the file filter. Here the
docks' buttons never take focus, a panel that was used by mouse hands the focus back to the
canvas (except the file list, where typing finds a file: Enter or Esc hand it back), text fields
and spin boxes give it back on Enter or Esc (the filter's clear button too), and stale status
messages are replaced as soon as what they describe is over. Also: the file list's counts follow
edits before any save.
"""

from __future__ import annotations

import dataclasses

from PyQt5.QtCore import QEvent, QObject, QRect, Qt, QTimer
from PyQt5.QtGui import QKeyEvent
from PyQt5.QtWidgets import (
    QAbstractButton,
    QAbstractSpinBox,
    QAction,
    QComboBox,
    QLabel,
    QLineEdit,
    QStatusBar,
    QWidget,
)

from ...dataset import FileInfo, Status
from ...review import Issue
from ..document import AnnotationDocument
from ..panels.files_panel import FilesPanel
from ..panels.objects_panel import ObjectsPanel
from ..panels.relations_panel import RelationsPanel
from .canvas_layout import LayoutReport
from .scene import AnnotationScene
from .view import CanvasView


def _widgets_in(widget: QWidget) -> list[QWidget]:
    """``widget.findChildren(QWidget)``, asked again once when PyQt reports an exception it left
    pending while wrapping the children (seen intermittently in 1 of about 4 full test runs:
    SystemError over "QBoxLayout(...): not enough arguments", cause not found yet)."""
    try:
        return widget.findChildren(QWidget)
    except SystemError:
        return widget.findChildren(QWidget)


class CanvasFlow(QObject):
    """Wires the focus and message fixes over the widgets it is given, once they exist."""

    def __init__(self, doc: AnnotationDocument, scene: AnnotationScene, view: CanvasView,
                 status_bar: QStatusBar, relations_panel: RelationsPanel,
                 files_panel: FilesPanel, objects_panel: ObjectsPanel,
                 other_panels: list[QWidget], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.doc, self.view, self.bar, self.files_panel = doc, view, status_bar, files_panel
        for dock_widget in (relations_panel, files_panel, objects_panel, *other_panels):
            for child in _widgets_in(dock_widget):
                if isinstance(child, (QAbstractButton, QComboBox)) and \
                        not (isinstance(child, QComboBox) and child.isEditable()):
                    child.setFocusPolicy(Qt.FocusPolicy.NoFocus)  # a click must not steal keys
                elif isinstance(child, (QLineEdit, QAbstractSpinBox)):
                    # A spin box (the pose dock's Tolerance) keeps Enter to itself: filtered on
                    # the box, not its inner field, or D and A stayed in it after Enter.
                    child.setFocusPolicy(Qt.FocusPolicy.ClickFocus)  # never reached by hand-over
                    child.installEventFilter(self)
                    for act in child.findChildren(QAction, "_q_qlineeditclearaction"):
                        act.triggered.connect(self.canvas_focus)  # its clear (x) button
        rp = relations_panel
        for signal in (rp.predicate_clicked, rp.create_clicked, rp.reverse_clicked,
                       rp.delete_clicked):
            signal.connect(self.canvas_focus)
        # A click in the file list keeps the keys there (digits find a file by name and never
        # reach the canvas's predicate keys); Enter opens the file and gives them back, Esc too.
        files_panel.view.activated.connect(self.canvas_focus)
        files_panel.view.installEventFilter(self)
        objects_panel.box_clicked.connect(self.canvas_focus)
        # Plates with no room show only on hover: say how many, or the user never knows.
        self.plates_label = QLabel()
        self.plates_label.setObjectName("hidden_plates_label")
        self.plates_label.setContentsMargins(0, 0, 14, 0)  # apart from the session label
        self.plates_label.hide()
        status_bar.insertPermanentWidget(0, self.plates_label)
        scene.layout_changed.connect(self.show_hidden_plates)

    def show_hidden_plates(self, report: LayoutReport) -> None:
        hidden = report.hidden_plates
        self.plates_label.setText(f"{hidden} plate{'s' if hidden != 1 else ''} hidden")
        self.plates_label.setToolTip(report.summary() + (
            "; dense graph: plates of the selected and hovered arrows only" if report.dense
            else ""))
        self.plates_label.setVisible(hidden > 0)

    def canvas_focus(self, *_args: object) -> None:
        """Give the keys back to the canvas after the event that used a panel is done."""
        QTimer.singleShot(0, lambda: self.view.setFocus(Qt.FocusReason.OtherFocusReason))

    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        if not isinstance(event, QKeyEvent) or event.type() != QEvent.Type.KeyPress:
            return super().eventFilter(obj, event)
        if obj is self.files_panel.view:
            if event.key() == Qt.Key.Key_Escape:
                self.view.setFocus(Qt.FocusReason.OtherFocusReason)
                return True
            return False
        if isinstance(obj, (QLineEdit, QAbstractSpinBox)):
            if event.key() in (Qt.Key.Key_Escape, Qt.Key.Key_Return, Qt.Key.Key_Enter):
                self.view.setFocus(Qt.FocusReason.OtherFocusReason)
                return event.key() == Qt.Key.Key_Escape
        return super().eventFilter(obj, event)

    # ---- status messages ------------------------------------------------------------------
    def clear_hint(self, hint: str) -> None:
        """Drop a lasting hint once the step it describes is over (another message stays)."""
        if self.bar.currentMessage() == hint:
            self.bar.clearMessage()

    # ---- file list counts follow edits ----------------------------------------------------
    def update_file_counts(self, issues: list[Issue]) -> None:
        """The open image's row in the file list shows its current counts, issues and verified
        mark (the row said "labelled" after Space until the save, "verified" after its undo)."""
        name, ann = self.doc.name or None, self.doc.ann
        if name is None or ann is None:
            return
        model = self.files_panel.model
        old = model.infos.get(name)
        flagged = sum(1 for r in ann.relations.values() if r.flag) + len(ann.unresolved)
        if old is None:
            status = Status.VERIFIED if ann.verified else Status.ANNOTATED
            old = FileInfo(status if not ann.is_empty() else Status.NONE)
        new = dataclasses.replace(old, boxes=len(ann.boxes), relations=len(ann.relations),
                                  flagged=flagged, issues=len(issues))
        if old.status == Status.NONE and not ann.is_empty():
            new.status = Status.ANNOTATED
        if new.status in (Status.ANNOTATED, Status.VERIFIED):  # Space, its undo: as on screen
            new.status = Status.VERIFIED if ann.verified else Status.ANNOTATED
        if new != old or name not in model.infos:
            model.set_info(name, new)


def screen_rect_of(scene: AnnotationScene, view: CanvasView, box_ids: list[int]
                   ) -> QRect | None:
    """Where ``box_ids`` are on the screen (global pixels): what a dialog must not cover."""
    rect = None
    for bid in box_ids:
        item = scene.boxes.get(bid)
        if item is None:
            continue
        viewport = view.viewport()
        assert viewport is not None
        r = view.mapFromScene(item.scene_rect_now()).boundingRect()
        r = QRect(viewport.mapToGlobal(r.topLeft()), r.size())
        rect = r if rect is None else rect.united(r)
    return rect
