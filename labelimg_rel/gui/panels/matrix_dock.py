"""The relation matrix in the window: a dock for the window to tab with the predicate panel,
following the canvas selection, the review's issues and the pending suggestions; Ctrl+M puts
the keyboard in it, so a frame's relations are reviewed and fixed without the mouse."""

from __future__ import annotations

from PyQt5.QtWidgets import QDockWidget, QWidget

from ...model import LabelSet
from ..canvas.scene import AnnotationScene
from ..document import AnnotationDocument
from ..editing import EditController
from ..reporting import Reporter
from .matrix_panel import RelationMatrixPanel


class MatrixDock:
    """The panel and its dock. The window connects :attr:`relations_selected` (a cell's
    relations) to its selection, and :attr:`enter_pressed`/:attr:`escape_pressed` to what
    Enter and Esc mean on the canvas (one meaning, stated there)."""

    def __init__(self, doc: AnnotationDocument, editor: EditController, labels: LabelSet,
                 scene: AnnotationScene, report: Reporter, parent: QWidget | None = None
                 ) -> None:
        self.panel = panel = RelationMatrixPanel(doc, editor, labels)
        self.dock = QDockWidget("Matrix", parent)
        self.dock.setObjectName("relation_matrix_dock")
        self.dock.setWidget(panel)
        self.dock.visibilityChanged.connect(panel.shown_on_screen)
        panel.pair_selected.connect(lambda s, o: scene.set_picks([s, o]))
        panel.message.connect(lambda text: report.message(text, 4000))
        scene.selectionChanged.connect(
            lambda: panel.follow_relations(scene.selected_relation_ids()))
        self.relations_selected = panel.relations_selected
        self.enter_pressed = panel.view.enter_pressed
        self.escape_pressed = panel.view.escape_pressed

    def focus(self) -> None:
        """Ctrl+M: the matrix in front, with the keyboard."""
        self.dock.show()
        self.dock.raise_()
        self.panel.view.setFocus()
