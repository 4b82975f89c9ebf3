"""The open image's annotation plus its undo stack, with signals the views listen to.

Views never change the model directly: they build a command from ``commands.py`` and ``push`` it,
so every edit is undoable and marks the image dirty (the undo stack's clean state *is* the saved
state, so there is no separate dirty flag to forget).

Each image has its own undo stack, and the stacks of the images left are kept (the last
``KEEP_STACKS``): reopening an image gives its undo history back, as long as its file on disk is
still the version the stack ends at (the stamp ``load`` is given equals the one kept). Edits
that were left unsaved (discarded) are undone first, so the stack comes back at the saved state
with those edits on redo.

Every command step tells its effect twice: once per id (``box_changed`` ... ``relation_removed``,
for views that follow one item at a time) and then once as a whole (``changed``, a
:class:`Change`), so a view of a dense frame handles "870 relations accepted" in one pass and
touches only those items, instead of 870 passes each redoing what the others did.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from PyQt5.QtCore import QCoreApplication, QEvent, QObject, pyqtSignal
from PyQt5.QtWidgets import QUndoCommand, QUndoGroup, QUndoStack

from ..model import ImageAnnotation

KEEP_STACKS = 50
_INPUT = {QEvent.Type.KeyPress, QEvent.Type.ShortcutOverride, QEvent.Type.MouseButtonPress,
          QEvent.Type.MouseButtonDblClick, QEvent.Type.Wheel}
UNKNOWN = object()  # no stamp given: the file's version is not known, nothing is kept


def same_version(a: object, b: object) -> bool:
    """Two file stamps (None: no file) name the same bytes."""
    if a is UNKNOWN or b is UNKNOWN:
        return False
    if a is None or b is None:
        return a is b
    return a.same_content(b)  # type: ignore[attr-defined]


@dataclass(frozen=True)
class Change:
    """What one command step changed, by id. A view applies it in field order (relations
    removed, boxes removed, boxes, relations), which is always valid: a relation goes before
    its box, a box comes back before its relations."""

    relations_removed: tuple[int, ...] = ()
    boxes_removed: tuple[int, ...] = ()
    boxes: tuple[int, ...] = ()  # added, moved, resized or relabelled
    relations: tuple[int, ...] = ()  # added, predicate changed or reversed


class AnnotationDocument(QObject):
    reset = pyqtSignal()
    box_changed = pyqtSignal(int)  # added, moved, resized or relabelled
    box_removed = pyqtSignal(int)
    relation_changed = pyqtSignal(int)  # added, predicate changed or reversed
    relation_removed = pyqtSignal(int)
    verified_changed = pyqtSignal(bool)
    read_only_changed = pyqtSignal(bool)
    edited = pyqtSignal()  # the undo stack moved (push, undo, redo); not emitted by load()
    changed = pyqtSignal(object)  # a Change: one command's effect, after its per-id signals
    # After reset, for the views that may follow the canvas (the docks): at once, or once the
    # new image's first frame is painted when the window sets ``defer_views``. An edit
    # signal while it is pending sends it first, so no dock applies an edit to the last image.
    views_reset = pyqtSignal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.ann: ImageAnnotation | None = None
        self.name: str = ""
        self.source_path: str | None = None
        self.read_only_reason: str | None = None
        self.stamp: object = UNKNOWN  # the file's version the undo stack's clean state is
        self.undo_group = QUndoGroup(self)  # undo actions and views follow the open image's
        self._stack = self._new_stack()
        self._kept: OrderedDict[str, tuple[ImageAnnotation, QUndoStack, object]] = OrderedDict()
        self._loading = False
        self.defer_views: Callable[[Callable[[], None]], None] | None = None
        self._views_pending = False
        # Connected before any view: these run first, so a pending views_reset goes out
        # before the edit reaches the docks.
        for signal in (self.box_changed, self.box_removed, self.relation_changed,
                       self.relation_removed, self.verified_changed, self.edited,
                       self.changed):
            signal.connect(self.flush_views)
        self.undo_group.indexChanged.connect(self._index_changed)

    def announce(self, relations_removed: Iterable[int] = (), boxes_removed: Iterable[int] = (),
                 boxes: Iterable[int] = (), relations: Iterable[int] = ()) -> None:
        """Tell the views what a command just did to the model: each id on its own signal,
        then the whole as one ``changed``."""
        change = Change(tuple(relations_removed), tuple(boxes_removed), tuple(boxes),
                        tuple(relations))
        for rid in change.relations_removed:
            self.relation_removed.emit(rid)
        for bid in change.boxes_removed:
            self.box_removed.emit(bid)
        for bid in change.boxes:
            self.box_changed.emit(bid)
        for rid in change.relations:
            self.relation_changed.emit(rid)
        self.changed.emit(change)

    @property
    def undo_stack(self) -> QUndoStack:
        return self._stack

    def _new_stack(self) -> QUndoStack:
        stack = QUndoStack(self)
        self.undo_group.addStack(stack)
        self.undo_group.setActiveStack(stack)
        return stack

    def _drop(self, stack: QUndoStack) -> None:
        self.undo_group.removeStack(stack)
        stack.deleteLater()

    def _keep_current(self) -> bool:
        """Set the open image's undo stack aside for a return to it; False: nothing worth it."""
        stack = self._stack
        if self.ann is None or not self.name or self.read_only or self.stamp is UNKNOWN \
                or stack.count() == 0:
            return False
        if not stack.isClean():
            if stack.cleanIndex() < 0:
                return False  # the saved state was undone past or merged away
            stack.setIndex(stack.cleanIndex())  # the unsaved edits were dropped: on redo
        self._kept[self.name] = (self.ann, stack, self.stamp)
        self._kept.move_to_end(self.name)
        while len(self._kept) > KEEP_STACKS:
            self._drop(self._kept.popitem(last=False)[1][1])
        self._stack = self._new_stack()
        return True

    def kept_names(self) -> list[str]:
        """Images whose undo history is kept for a return (oldest first)."""
        return list(self._kept)

    def _index_changed(self, _index: int) -> None:
        if not self._loading:  # load() announces itself once, through reset
            self.edited.emit()

    @property
    def read_only(self) -> bool:
        return self.read_only_reason is not None

    def load(self, ann: ImageAnnotation, name: str, source_path: str | None,
             read_only_reason: str | None = None, stamp: object = UNKNOWN) -> bool:
        """Show ``ann`` (``stamp``: the version of the file it was read from). True when the
        image's kept undo history came back instead (``ann`` then is the kept model, which
        the file still holds)."""
        self._loading = True
        restored = False
        try:
            if not self._keep_current():
                self._stack.clear()
            kept = self._kept.pop(name, None)
            if kept is not None:
                if read_only_reason is None and same_version(kept[2], stamp):
                    self._drop(self._stack)
                    ann, self._stack, restored = kept[0], kept[1], True
                else:
                    self._drop(kept[1])  # the file changed since: that history is of another
            self.ann, self.name, self.source_path, self.stamp = ann, name, source_path, stamp
            self.undo_group.setActiveStack(self._stack)
        finally:
            self._loading = False
        self.read_only_reason = read_only_reason
        self._reset()
        self.read_only_changed.emit(self.read_only)
        return restored

    def _reset(self) -> None:
        self.reset.emit()
        if self.defer_views is None:
            self._views_pending = False
            self.views_reset.emit()
        elif not self._views_pending:  # one views_reset for any number of loads before it
            self._views_pending = True
            self.defer_views(self.flush_views)
            app = QCoreApplication.instance()
            if app is not None:  # input waiting in the queue acts on current docks
                app.installEventFilter(self)

    def flush_views(self, *_args: object) -> None:
        """Send the pending views_reset now (nothing when none is pending)."""
        if self._views_pending:
            self._views_pending = False
            app = QCoreApplication.instance()
            if app is not None:
                app.removeEventFilter(self)
            self.views_reset.emit()

    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        """While views_reset is pending (only then is this installed): a key or click, e.g.
        an arrow key in the matrix queued behind the D that opened this image, first brings
        the docks to this image."""
        if event is not None and event.type() in _INPUT:
            self.flush_views()
        return False

    def unload(self) -> None:
        """No image is open (another folder was opened): the views show nothing."""
        self.ann, self.name, self.source_path, self.read_only_reason = None, "", None, None
        self.stamp = UNKNOWN
        self._loading = True
        try:
            self.undo_stack.clear()
            for _ann, stack, _stamp in self._kept.values():  # names of the folder left
                self._drop(stack)
            self._kept.clear()
        finally:
            self._loading = False
        self._reset()
        self.read_only_changed.emit(False)

    def allow_overwrite(self) -> None:
        """The user chose to replace an unreadable file: edits and saves are allowed again."""
        self.read_only_reason = None
        self.read_only_changed.emit(False)

    def is_dirty(self) -> bool:
        return not self.undo_stack.isClean()

    def mark_saved(self, stamp: object = UNKNOWN) -> None:
        """The model is what the file holds now (``stamp``: its version; unknown when the
        edits went elsewhere or were dropped, so the history is not kept for a return)."""
        self.stamp = stamp
        self.undo_stack.setClean()

    def push(self, command: QUndoCommand) -> bool:
        if self.ann is None or self.read_only:
            return False
        self.undo_stack.push(command)
        return True

    def push_all(self, text: str, commands: Sequence[QUndoCommand]) -> bool:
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
