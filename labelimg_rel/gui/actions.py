"""The window's actions, menus and toolbar: the keyboard map (README's key table) in one place."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import QAction, QDockWidget, QMenu, QToolBar

from .panels.matrix_dock import focus_matrix
from .panels.stats_dialog import open_stats
from .window_layout import style_toolbar

if TYPE_CHECKING:
    from .main_window import MainWindow


def _action(w: MainWindow, text: str, slot, shortcut: str | list[str] | None = None,  # noqa: ANN001
            checkable: bool = False) -> QAction:
    act = QAction(text, w)
    if shortcut:
        keys = [shortcut] if isinstance(shortcut, str) else shortcut
        act.setShortcuts([QKeySequence(k) for k in keys])
    act.setCheckable(checkable)
    act.triggered.connect(slot)
    w.addAction(act)
    return act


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
    # Added by the features that own them (camera overlay, calibration, carry-forward).
    camera: QAction | None = None
    calibrate: QAction | None = None
    load_predictions: QAction | None = None
    carry: QAction | None = None
    menus: dict[str, QMenu] = field(default_factory=dict)  # "file", "edit", "view"
    toolbar: QToolBar | None = None

    def menu(self, name: str) -> QMenu:
        return self.menus[name]


def build_actions(w: MainWindow) -> Actions:
    """Create the window's actions, then its menus and toolbar."""

    def a(*args, **kwargs) -> QAction:  # noqa: ANN002, ANN003
        return _action(w, *args, **kwargs)

    stack = w.doc.undo_group  # the open image's stack, whichever it is
    undo = stack.createUndoAction(w, "&Undo")
    undo.setShortcut(QKeySequence("Ctrl+Z"))
    redo = stack.createRedoAction(w, "&Redo")
    redo.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])
    acts = Actions(
        undo=undo,
        redo=redo,
        open_dir=a("&Open Dir…", w.choose_dir, "Ctrl+U"),
        save_dir=a("Change &Save Dir…", w.choose_save_dir),
        poses=a("Load Robot &Poses…", w.choose_poses),
        export=a("&Export Visual Genome…", w.export_dialog),
        save=a("&Save", w.save, "Ctrl+S"),
        next_image=a("&Next Image", lambda: w.step(1), "D"),
        prev_image=a("&Previous Image", lambda: w.step(-1), "A"),
        verify=a("&Verify Image", w.editor.toggle_verified, "Space"),
        autosave=a("&Autosave on image change", w._set_autosave, checkable=True),
        quit=a("&Quit", w.close, "Ctrl+Q"),
        draw=a("Create &Box", w.start_drawing, "W"),
        delete=a("&Delete", w.editor.delete_selected, "Delete"),
        duplicate=a("D&uplicate Box", w.editor.duplicate_selected, "Ctrl+D"),
        relabel=a("Edit &Label", w._relabel_selected, "Ctrl+E"),
        relate=a("Create &Predicate", lambda: w.editor.relate_picked(), "R"),
        reverse=a("Re&verse Relation", w._reverse_selected, "Ctrl+R"),
        overwrite=a("Allow &Overwriting Unreadable File", w._allow_overwrite),
        suggest=a("&Suggest Relations", w.editor.suggest, "G"),
        # N: the next image with issues; while frames are ranked by disagreement with loaded
        # predictions (the Files list's Order, the dock's checkbox), the next one down that rank
        next_issue=a("Next Image with &Issues",
                     lambda: w.predictions.next_ranked() if w.frame_ranking.active
                     else w.next_with_issues(), "N"),
        inverse=a("Create &Inverse Relations", w._set_inverse, checkable=True),
        geometry=a("Check Predicates Against &Geometry", w._set_geometry, checkable=True),
        zoom_in=a("Zoom &In", lambda: w.view.zoom_by(1.25), ["Ctrl++", "Ctrl+="]),
        zoom_out=a("Zoom &Out", lambda: w.view.zoom_by(0.8), "Ctrl+-"),
        fit=a("&Fit Window", w.view.fit_window, "Ctrl+F"),
        fit_width=a("Fit &Width", w.view.fit_width, "Ctrl+Shift+F"),
        focus=a("Only the &Focused Box's Relations", w.scene.set_focus_only, "F",
                checkable=True),
        matrix=a("Relation &Matrix", lambda: focus_matrix(w), "Ctrl+M"),
        stats=a("Dataset &Statistics…", lambda: open_stats(w, w.stats_inputs), "Ctrl+I"),
        reference_format=a(
            "Save in &Reference JSON Format",
            lambda on: w.session.set_save_format("reference" if on else "voc"),
            checkable=True),
    )
    acts.autosave.setChecked(w.prefs.autosave)
    acts.inverse.setChecked(w.prefs.flag("inverse_completion", True))
    w.editor.inverse_completion = acts.inverse.isChecked()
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
                            None, acts.overwrite, w.history_dock.toggleViewAction()],
        ("view", "&View"): [acts.zoom_in, acts.zoom_out, acts.fit, acts.fit_width, None,
                            acts.focus, acts.matrix, acts.stats, None,
                            *(dock.toggleViewAction() for dock in w.findChildren(QDockWidget))],
    }
    for (name, title), entries in layout.items():
        menu = acts.menus[name] = w.menuBar().addMenu(title)
        menu.setObjectName(name + "_menu")
        for act in entries:
            menu.addSeparator() if act is None else menu.addAction(act)
    toolbar = acts.toolbar = w.addToolBar("Tools")
    toolbar.setObjectName("tools_toolbar")
    toolbar.setFocusPolicy(Qt.NoFocus)
    for act in (acts.open_dir, acts.prev_image, acts.next_image, acts.save, None, acts.draw,
                acts.relate, acts.suggest, acts.focus, None, acts.verify, acts.next_issue,
                acts.fit):
        toolbar.addSeparator() if act is None else toolbar.addAction(act)
    style_toolbar(acts)
    return acts
