"""The window's actions, menus and toolbar: the keyboard map (README's key table) in one place."""

from __future__ import annotations

from typing import TYPE_CHECKING

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QKeySequence
from PyQt5.QtWidgets import QAction, QDockWidget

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


def build_actions(w: MainWindow) -> None:
    """Create the actions as attributes of ``w`` (tests trigger them), then menus and toolbar."""

    def a(*args, **kwargs) -> QAction:  # noqa: ANN002, ANN003
        return _action(w, *args, **kwargs)

    stack = w.doc.undo_stack
    w.undo_action = stack.createUndoAction(w, "&Undo")
    w.undo_action.setShortcut(QKeySequence("Ctrl+Z"))
    w.redo_action = stack.createRedoAction(w, "&Redo")
    w.redo_action.setShortcuts([QKeySequence("Ctrl+Shift+Z"), QKeySequence("Ctrl+Y")])

    w.open_action = a("&Open Dir…", w.choose_dir, "Ctrl+U")
    w.save_dir_action = a("Change &Save Dir…", w.choose_save_dir)
    w.poses_action = a("Load Robot &Poses…", w.choose_poses)
    w.export_action = a("&Export Visual Genome…", w.export_dialog)
    w.save_action = a("&Save", w.save, "Ctrl+S")
    w.next_action = a("&Next Image", lambda: w.step(1), "D")
    w.prev_action = a("&Previous Image", lambda: w.step(-1), "A")
    w.verify_action = a("&Verify Image", w.editor.toggle_verified, "Space")
    w.autosave_action = a("&Autosave on image change", w._set_autosave,
                             checkable=True)
    w.autosave_action.setChecked(w.prefs.autosave)
    w.quit_action = a("&Quit", w.close, "Ctrl+Q")
    w.draw_action = a("Create &Box", w.start_drawing, "W")
    w.delete_action = a("&Delete", w.editor.delete_selected, "Delete")
    w.duplicate_action = a("D&uplicate Box", w.editor.duplicate_selected, "Ctrl+D")
    w.relabel_action = a("Edit &Label", w._relabel_selected, "Ctrl+E")
    w.relate_action = a("Create &Predicate", lambda: w.editor.relate_picked(), "R")
    w.reverse_action = a("Re&verse Relation", w._reverse_selected, "Ctrl+R")
    w.overwrite_action = a("Allow &Overwriting Unreadable File", w._allow_overwrite)
    w.suggest_action = a("&Suggest Relations", w.editor.suggest, "G")
    w.next_issue_action = a("Next Image with &Issues", w.next_with_issues, "N")
    w.inverse_action = a("Create &Inverse Relations", w._set_inverse, checkable=True)
    w.inverse_action.setChecked(w.prefs.flag("inverse_completion", True))
    w.editor.inverse_completion = w.inverse_action.isChecked()
    w.geometry_action = a("Check Predicates Against &Geometry", w._set_geometry,
                             checkable=True)
    w.geometry_action.setChecked(w.prefs.flag("geometry_check", False))
    w.zoom_in_action = a("Zoom &In", lambda: w.view.zoom_by(1.25),
                            ["Ctrl++", "Ctrl+="])
    w.zoom_out_action = a("Zoom &Out", lambda: w.view.zoom_by(0.8), "Ctrl+-")
    w.fit_action = a("&Fit Window", w.view.fit_window, "Ctrl+F")
    w.fit_width_action = a("Fit &Width", w.view.fit_width, "Ctrl+Shift+F")
    w.focus_action = a("Only the &Focused Box's Relations", w.scene.set_focus_only, "F",
                       checkable=True)
    w.matrix_action = a("Relation &Matrix", lambda: focus_matrix(w), "Ctrl+M")
    w.stats_action = a("Dataset &Statistics…", lambda: open_stats(w), "Ctrl+I")
    w.reference_format_action = a(
        "Save in &Reference JSON Format",
        lambda on: w.session.set_save_format("reference" if on else "voc"), checkable=True)
    w.reference_format_action.setToolTip("Save this image folder as <stem>.json for the "
                                         "reference tool (remembered per folder); off: VOC")
    menus = {
        "&File": [w.open_action, w.save_dir_action, w.poses_action,
                  w.save_action, w.reference_format_action, w.export_action, None,
                  w.next_action, w.prev_action, w.verify_action, None,
                  w.autosave_action, None, w.quit_action],
        "&Edit": [w.undo_action, w.redo_action, None, w.draw_action,
                  w.relabel_action, w.duplicate_action, w.delete_action, None,
                  w.relate_action, w.reverse_action, w.suggest_action,
                  w.inverse_action, None, w.next_issue_action, w.geometry_action,
                  None, w.overwrite_action],
        "&View": [w.zoom_in_action, w.zoom_out_action, w.fit_action,
                  w.fit_width_action, None, w.focus_action, w.matrix_action,
                  w.stats_action],
    }
    for title, actions in menus.items():
        menu = w.menuBar().addMenu(title)
        for act in actions:
            menu.addSeparator() if act is None else menu.addAction(act)
    edit_menu = w.menuBar().actions()[1].menu()
    edit_menu.addAction(w.history_dock.toggleViewAction())
    view_menu = w.menuBar().actions()[2].menu()
    view_menu.addSeparator()
    for dock in w.findChildren(QDockWidget):
        view_menu.addAction(dock.toggleViewAction())
    toolbar = w.toolbar = w.addToolBar("Tools")
    toolbar.setObjectName("tools_toolbar")
    toolbar.setFocusPolicy(Qt.NoFocus)
    for act in (w.open_action, w.prev_action, w.next_action, w.save_action, None,
                w.draw_action, w.relate_action, w.suggest_action, w.focus_action, None,
                w.verify_action, w.next_issue_action, w.fit_action):
        toolbar.addSeparator() if act is None else toolbar.addAction(act)
    style_toolbar(w)

