"""The Edit menu tells the undo list from the file's kept versions: its dock toggle read
"History", right above "File Versions…" (Ctrl+H), and a newcomer took it for the file's
history. It is "Undo History" in the Edit and View menus; the dock's tab stays "History"."""

from PyQt5.QtWidgets import QMenu


def _texts(menu: QMenu) -> list[str]:
    return [a.text().replace("&", "") for a in menu.actions() if not a.isSeparator()]


def test_edit_menu_tells_undo_history_from_file_versions(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    edit, view = _texts(window.acts.menu("edit")), _texts(window.acts.menu("view"))
    assert "Undo History" in edit and "File Versions…" in edit
    assert "History" not in edit and "History" not in view
    assert "Undo History" in view
    toggle = next(a for a in window.acts.menu("edit").actions()
                  if a.text().replace("&", "") == "Undo History")
    toggle.trigger()  # it opens the undo list, the History tab
    assert window.history_dock.isVisible() and window.history_dock.windowTitle() == "History"
