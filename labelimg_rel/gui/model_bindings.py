"""Qt views kept in step with the Qt-free models (``labelimg_rel/selection.py``,
``labelimg_rel/autosave.py``): each binding copies the model into the view at once, the view's
changes into the model, and the model's changes back into the view."""

from __future__ import annotations

from PyQt5.QtWidgets import QAction

from ..autosave import Autosave
from ..selection import Selection
from .canvas.scene import AnnotationScene


def bind_autosave(toggle: QAction, autosave: Autosave) -> None:
    """The menu toggle shows the preference; checking it (by click or ``setChecked``) sets
    the preference, and a change of the preference checks it."""
    def toggled(on: bool) -> None:
        autosave.set(on)

    toggle.setChecked(autosave.on)
    toggle.toggled.connect(toggled)
    autosave.observe(toggle.setChecked)


def bind_scene_selection(scene: AnnotationScene, selection: Selection) -> None:
    """The canvas mirrors what the user selects into ``selection``; what another view puts
    into ``selection`` is selected on the canvas (ids it does not show are dropped from the
    model again, so the two never disagree). Bind before other observers of the selection:
    they then read a selection the canvas already shows."""

    def on_canvas() -> tuple[list[int], list[int]]:
        return scene.selected_box_ids(), scene.selected_relation_ids()

    def mirror() -> None:
        boxes, relations = on_canvas()
        if set(boxes) != set(selection.boxes) or set(relations) != set(selection.relations):
            selection.set(boxes, relations)

    def apply() -> None:
        boxes, relations = on_canvas()
        if set(boxes) != set(selection.boxes) or set(relations) != set(selection.relations):
            scene.select_only(selection.boxes, selection.relations)

    scene.selectionChanged.connect(mirror)
    selection.observe(apply)
