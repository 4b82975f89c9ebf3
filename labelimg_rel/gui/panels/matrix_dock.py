"""The relation matrix in the window: a dock tabbed with the predicate panel, following the
canvas selection, the review's issues and the pending suggestions; Ctrl+M puts the keyboard in
it, so a frame's relations are reviewed and fixed without the mouse."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PyQt5.QtWidgets import QDockWidget

from .matrix_panel import RelationMatrixPanel

if TYPE_CHECKING:
    from ..main_window import MainWindow


def attach_matrix(w: MainWindow, beside: QDockWidget) -> QDockWidget:
    """Create ``w.matrix_panel`` and its dock, tabbed with ``beside``; returns the dock."""
    panel = w.matrix_panel = RelationMatrixPanel(w.doc, w.editor, w.labels)
    dock = QDockWidget("Matrix", w)
    dock.setObjectName("relation_matrix_dock")
    dock.setWidget(panel)
    w.tabifyDockWidget(beside, dock)
    beside.raise_()
    dock.visibilityChanged.connect(panel.shown_on_screen)
    panel.relations_selected.connect(w._panel_selection_changed)
    panel.pair_selected.connect(lambda s, o: w.scene.set_picks([s, o]))
    panel.message.connect(lambda text: w.statusBar().showMessage(text, 4000))
    # Enter and Esc mean in the matrix what they mean on the canvas (one meaning, stated there).
    panel.view.enter_pressed.connect(w.view.enter_pressed)
    panel.view.escape_pressed.connect(w.view.escape_pressed)
    w.scene.selectionChanged.connect(
        lambda: panel.follow_relations(w.scene.selected_relation_ids()))
    return dock


def focus_matrix(w: MainWindow) -> None:
    w.matrix_dock.show()
    w.matrix_dock.raise_()
    w.matrix_panel.view.setFocus()
