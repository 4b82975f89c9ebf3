"""The open image's annotation plus its undo stack, with signals the views listen to.

Views never change the model directly: they build a command from ``commands.py`` and ``push`` it,
so every edit is undoable and marks the image dirty (the undo stack's clean state *is* the saved
state, so there is no separate dirty flag to forget).
"""

from __future__ import annotations

from PyQt5.QtCore import QObject, pyqtSignal
from PyQt5.QtWidgets import QUndoCommand, QUndoStack

from ..model import ImageAnnotation


class AnnotationDocument(QObject):
    reset = pyqtSignal()
    box_changed = pyqtSignal(int)  # added, moved, resized or relabelled
    box_removed = pyqtSignal(int)
    relation_changed = pyqtSignal(int)  # added, predicate changed or reversed
    relation_removed = pyqtSignal(int)
    verified_changed = pyqtSignal(bool)
    read_only_changed = pyqtSignal(bool)
    edited = pyqtSignal()  # the undo stack moved (push, undo, redo); not emitted by load()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.ann: ImageAnnotation | None = None
        self.name: str = ""
        self.source_path: str | None = None
        self.read_only_reason: str | None = None
        self.undo_stack = QUndoStack(self)
        self._loading = False
        self.undo_stack.indexChanged.connect(self._index_changed)

    def _index_changed(self, _index: int) -> None:
        if not self._loading:  # load() announces itself once, through reset
            self.edited.emit()

    @property
    def read_only(self) -> bool:
        return self.read_only_reason is not None

    def load(self, ann: ImageAnnotation, name: str, source_path: str | None,
             read_only_reason: str | None = None) -> None:
        self.ann = ann
        self.name = name
        self.source_path = source_path
        self._loading = True
        try:
            self.undo_stack.clear()
        finally:
            self._loading = False
        self.read_only_reason = read_only_reason
        self.reset.emit()
        self.read_only_changed.emit(self.read_only)

    def unload(self) -> None:
        """No image is open (another folder was opened): the views show nothing."""
        self.ann, self.name, self.source_path, self.read_only_reason = None, "", None, None
        self._loading = True
        try:
            self.undo_stack.clear()
        finally:
            self._loading = False
        self.reset.emit()
        self.read_only_changed.emit(False)

    def allow_overwrite(self) -> None:
        """The user chose to replace an unreadable file: edits and saves are allowed again."""
        self.read_only_reason = None
        self.read_only_changed.emit(False)

    def is_dirty(self) -> bool:
        return not self.undo_stack.isClean()

    def mark_saved(self) -> None:
        self.undo_stack.setClean()

    def push(self, command: QUndoCommand) -> bool:
        if self.ann is None or self.read_only:
            return False
        self.undo_stack.push(command)
        return True

    def push_all(self, text: str, commands: list[QUndoCommand]) -> bool:
        """Several commands as one undo step (one command is pushed as itself)."""
        if len(commands) == 1:
            return self.push(commands[0])
        if self.ann is None or self.read_only or not commands:
            return False
        self.undo_stack.beginMacro(text)
        for command in commands:
            self.undo_stack.push(command)
        self.undo_stack.endMacro()
        return True
