"""The window's actions, menus and toolbar: the keyboard map (README's key table) in one place.

Each key means one thing, stated here. Where a key's job depends on context, the context is
explicit state the slot consults: Space asks the carried boxes whether any are pending before
it verifies (:func:`space`), Enter accepts the first kind of pending item it finds
(:func:`enter`), N asks whether frames are ranked by disagreement (:func:`next_issue`); no
feature reconnects a key at run time.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import QAction, QDockWidget, QMainWindow, QMenu, QToolBar

from ..carried_boxes import CarriedBoxes
from ..predictions_rank import FrameRanking
from ..propagate import propagated_note
from ..view_state import ReviewOptions
from .canvas.carry import CarryForward
from .canvas.scene import AnnotationScene
from .canvas.view import CanvasView
from .document import AnnotationDocument
from .editing import EditController
from .settings import Preferences
from .shortcuts_help import ShortcutsHelp


class _SaveFormats(Protocol):
    def set_save_format(self, save_format: str) -> bool: ...


class ActionHost(Protocol):
    """What the table calls: the window's own commands and the parts it was built from."""

    doc: AnnotationDocument
    editor: EditController
    scene: AnnotationScene
    view: CanvasView
    prefs: Preferences
    review_options: ReviewOptions

    @property
    def session(self) -> _SaveFormats: ...

    def choose_dir(self) -> None: ...
    def choose_save_dir(self) -> None: ...
    def choose_poses(self) -> None: ...
    def export_dialog(self) -> None: ...
    def save(self) -> bool: ...
    def step(self, delta: int) -> None: ...
    def set_autosave(self, on: bool) -> None: ...
    def start_drawing(self) -> None: ...
    def relabel_selected(self) -> None: ...
    def reverse_selected(self) -> None: ...
    def allow_overwrite(self) -> None: ...
    def next_with_issues(self) -> None: ...
    def set_inverse(self, on: bool) -> None: ...
    def set_geometry(self, on: bool) -> None: ...


def _action(w: QMainWindow, text: str, slot: Callable[..., object],
            shortcut: str | list[str] | None = None, checkable: bool = False) -> QAction:
    act = QAction(text, w)
    if shortcut:
        keys = [shortcut] if isinstance(shortcut, str) else shortcut
        act.setShortcuts([QKeySequence(k) for k in keys])
    act.setCheckable(checkable)
    if checkable:  # the slot gets the new state; others get no argument

        def toggled(on: bool) -> None:
            slot(on)

        act.triggered.connect(toggled)
    else:

        def run() -> None:
            slot()

        act.triggered.connect(run)
    w.addAction(act)
    return act


class _PendingPredictions(Protocol):
    def accept_shown(self) -> bool: ...


NOTHING_TO_ACCEPT = "Nothing pending to accept (G suggests relations for this frame)"


def enter(predictions: _PendingPredictions, carry: CarryForward,
          editor: EditController) -> None:
    """Enter (on the canvas or in the matrix) accepts what is pending, first found first: the
    predictions on screen, else the carried boxes, else G's suggestions."""
    if not predictions.accept_shown() and not carry.accept() \
            and not editor.accept_all_pending():
        editor.message.emit(NOTHING_TO_ACCEPT)  # Enter did nothing and said nothing


def space(carried: CarriedBoxes, carry: CarryForward, doc: AnnotationDocument,
          editor: EditController, step: Callable[[int], None]) -> None:
    """Space. Carried boxes pending: accept them, verified, and step on (with part of them not
    on screen: accept only, unverified, and stay; the status bar says why). A propagated,
    unverified frame: verify and step on. Otherwise toggle verified, as in LabelImg."""
    if carried.pending:
        if carry.accept_seen():
            step(1)
        return
    ann = doc.ann
    if ann is not None and not ann.verified and propagated_note(ann) is not None:
        editor.toggle_verified()
        step(1)
        return
    editor.toggle_verified()


def on_selected(w: ActionHost, run: Callable[[], object], nothing: str,
                arrows: bool = False) -> Callable[[], None]:
    """``run`` when a box (or, with ``arrows``, an arrow) is selected; else the status bar
    says what to select (Del, Ctrl+D and Ctrl+E did nothing and said nothing)."""

    def go() -> None:
        scene = w.scene
        if w.doc.ann is not None and not scene.selected_box_ids() \
                and not (arrows and scene.selected_relation_ids()):
            w.editor.message.emit(nothing)
            return
        run()

    return go


FOCUS_ON = "Focus on: only the selected or hovered box's arrows show (F again: all)"
FOCUS_OFF = "Focus off: every arrow shows"


def focus_only(w: ActionHost, on: bool) -> None:
    """F: the canvas shows only the focused box's arrows; the status bar says which mode is on
    (with no box selected nothing changed on screen, and F looked dead)."""
    w.scene.set_focus_only(on)
    w.editor.message.emit(FOCUS_ON if on else FOCUS_OFF)


class _RankedFrames(Protocol):
    def next_ranked(self) -> None: ...


def next_issue(ranking: FrameRanking, ranked: _RankedFrames, w: ActionHost) -> None:
    """N: the next image with issues; while frames are ranked by disagreement with loaded
    predictions (the Files list's Order box, the Predictions dock's checkbox), the next frame
    down that ranking."""
    if ranking.active:
        ranked.next_ranked()
    else:
        w.next_with_issues()


@dataclass
class Actions:
    """Every command of the window by name: menus, toolbar, tests and scripts use these."""

    undo: QAction
    redo: QAction
    open_dir: QAction
    save_dir: QAction
    poses: QAction
    export: QAction
    save: QAction
    next_image: QAction
    prev_image: QAction
    verify: QAction
    autosave: QAction
    quit: QAction
    draw: QAction
    delete: QAction
    duplicate: QAction
    relabel: QAction
    relate: QAction
    reverse: QAction
    overwrite: QAction
    suggest: QAction
    next_issue: QAction
    inverse: QAction
    geometry: QAction
    zoom_in: QAction
    zoom_out: QAction
    fit: QAction
    fit_width: QAction
    focus: QAction
    matrix: QAction
    stats: QAction
    reference_format: QAction
    # Offered by the features that own them (camera overlay, calibration, carry-forward) and
    # placed by the window.
    camera: QAction | None = None
    calibrate: QAction | None = None
    load_predictions: QAction | None = None
    carry: QAction | None = None
    help: ShortcutsHelp | None = None  # Help → Keyboard Shortcuts (F1)
    menus: dict[str, QMenu] = field(default_factory=dict)  # "file", "edit", "view", "help"
    toolbar: QToolBar | None = None

    def menu(self, name: str) -> QMenu:
        return self.menus[name]


def build_actions(window: QMainWindow, w: ActionHost, carried: CarriedBoxes,
                  carry: CarryForward, focus_matrix: Callable[[], object],
                  open_stats: Callable[[], object], history_dock: QDockWidget,
                  docks: list[QDockWidget], ranking: FrameRanking,
                  ranked: _RankedFrames) -> Actions:
    """Create the window's actions (on ``window``, calling ``w``'s commands), then its menus
    (the View menu toggles ``docks``) and toolbar."""

    def a(text: str, slot: Callable[..., object], shortcut: str | list[str] | None = None,
          checkable: bool = False) -> QAction:
        return _action(window, text, slot, shortcut, checkable)

    stack = w.doc.undo_group  # the open image's stack, whichever it is
    undo = stack.createUndoAction(window, "&Undo")
    redo = stack.createRedoAction(window, "&Redo")
    assert undo is not None and redo is not None
    undo.setShortcut(QKeySequence("Ctrl+Z"))
    redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    # Ctrl+Z among dozens of arrows changed something unnamed: the status bar names the step
    # (the group's texts have moved on by the time these run, after its own slots).
    undo.triggered.connect(lambda: w.editor.message.emit(f"Undone: {stack.redoText()}"))
    redo.triggered.connect(lambda: w.editor.message.emit(f"Redone: {stack.undoText()}"))
    acts = Actions(
        undo=undo,
        redo=redo,
        open_dir=a("&Open Dir…", w.choose_dir, "Ctrl+U"),
        save_dir=a("Change Save &Dir…", w.choose_save_dir),
        poses=a("Load Robot &Poses…", w.choose_poses),
        export=a("&Export Visual Genome…", w.export_dialog),
        save=a("&Save", w.save, "Ctrl+S"),
        next_image=a("&Next Image", lambda: w.step(1), "D"),
        prev_image=a("Previous &Image", lambda: w.step(-1), "A"),
        verify=a("&Verify Image", lambda: space(carried, carry, w.doc, w.editor, w.step),
                 "Space"),
        autosave=a("&Autosave on image change", w.set_autosave, checkable=True),
        quit=a("&Quit", window.close, "Ctrl+Q"),
        draw=a("Create &Box", w.start_drawing, "W"),
        delete=a("&Delete", on_selected(w, w.editor.delete_selected, "Nothing selected to "
                                        "delete: click a box or an arrow first", arrows=True),
                 "Delete"),
        duplicate=a("Duplicate Bo&x", on_selected(w, w.editor.duplicate_selected,
                                                  "Select a box to duplicate first"), "Ctrl+D"),
        relabel=a("Edit &Label", on_selected(w, w.relabel_selected, "Select a box to relabel "
                                             "first (or double-click it)"), "Ctrl+E"),
        relate=a("Create &Predicate", lambda: w.editor.relate_picked(), "R"),
        reverse=a("Re&verse Relation", w.reverse_selected, "Ctrl+R"),
        overwrite=a("Allow &Overwriting Unreadable File", w.allow_overwrite),
        suggest=a("&Suggest Relations", w.editor.suggest, "G"),
        next_issue=a("&Next Image with Issues", lambda: next_issue(ranking, ranked, w), "N"),
        inverse=a("Create &Inverse Relations", w.set_inverse, checkable=True),
        geometry=a("Check Predicates Against &Geometry", w.set_geometry, checkable=True),
        zoom_in=a("Zoom &In", lambda: w.view.zoom_by(1.25), ["Ctrl++", "Ctrl+="]),
        zoom_out=a("Zoom &Out", lambda: w.view.zoom_by(0.8), "Ctrl+-"),
        fit=a("&Fit Window", w.view.fit_window, "Ctrl+F"),
        fit_width=a("Fit &Width", w.view.fit_width, "Ctrl+Shift+F"),
        focus=a("Only the Fo&cused Box's Relations", lambda on: focus_only(w, on), "F",
                checkable=True),
        matrix=a("Relation &Matrix", focus_matrix, "Ctrl+M"),
        stats=a("Dataset &Statistics…", open_stats, "Ctrl+I"),
        reference_format=a(
            "Save in &Reference JSON Format",
            lambda on: w.session.set_save_format("reference" if on else "voc"),
            checkable=True),
    )
    history = history_dock.toggleViewAction()
    assert history is not None
    # "History" beside "File Versions…" read as the file's history: this one is the undo list.
    history.setText("Undo &History")
    history.setToolTip("The open image's undo steps; click one to go back to it")
    acts.autosave.setChecked(w.prefs.autosave)
    acts.inverse.setChecked(w.prefs.flag("inverse_completion", True))
    acts.geometry.setChecked(w.review_options.geometry)
    acts.reference_format.setToolTip("Save this image folder as <stem>.json for the reference "
                                     "tool (remembered per folder); off: VOC")
    layout = {
        ("file", "&File"): [acts.open_dir, acts.save_dir, acts.poses, acts.save,
                            acts.reference_format, acts.export, None, acts.next_image,
                            acts.prev_image, acts.verify, None, acts.autosave, None, acts.quit],
        ("edit", "&Edit"): [acts.undo, acts.redo, None, acts.draw, acts.relabel,
                            acts.duplicate, acts.delete, None, acts.relate, acts.reverse,
                            acts.suggest, acts.inverse, None, acts.next_issue, acts.geometry,
                            None, acts.overwrite, history,
                            carry.action],
        ("view", "&View"): [acts.zoom_in, acts.zoom_out, acts.fit, acts.fit_width, None,
                            acts.focus, acts.matrix, acts.stats, None,
                            *(dock.toggleViewAction() for dock in docks)],
    }
    for (name, title), entries in layout.items():
        bar = window.menuBar()
        assert bar is not None
        menu = bar.addMenu(title)
        assert menu is not None
        acts.menus[name] = menu
        menu.setObjectName(name + "_menu")
        for act in entries:
            menu.addSeparator() if act is None else menu.addAction(act)
    acts.carry = carry.action
    # Help → Keyboard Shortcuts (F1): a newcomer had no list of the keys in the window.
    bar = window.menuBar()
    assert bar is not None
    help_menu = bar.addMenu("&Help")
    assert help_menu is not None
    help_menu.setObjectName("help_menu")
    acts.menus["help"] = help_menu
    acts.help = ShortcutsHelp(window, acts.menus.values())
    help_menu.addAction(acts.help.action)
    toolbar = acts.toolbar = window.addToolBar("Tools")
    assert toolbar is not None
    toolbar.setObjectName("tools_toolbar")
    toolbar.setFocusPolicy(Qt.FocusPolicy.NoFocus)
    for act in (acts.open_dir, acts.prev_image, acts.next_image, acts.save, None, acts.draw,
                acts.relate, acts.suggest, acts.focus, None, acts.verify, acts.next_issue,
                acts.fit):
        toolbar.addSeparator() if act is None else toolbar.addAction(act)
    return acts
