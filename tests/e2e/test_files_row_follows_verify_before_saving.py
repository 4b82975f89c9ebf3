"""Space marks the open image verified in the Files list at once, and its undo takes the mark
back: the row said "labelled" after Space until the save, and "verified" (with the footer's
count) after Ctrl+Z had unverified it; the canvas and the row disagreed."""

from gui_helpers import key
from PyQt5.QtCore import Qt


def test_files_row_follows_verify_before_saving(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    files = window.files_panel
    row = lambda: files.model.data(files.model.index(files.model.row_of(window.current)))  # noqa: E731
    assert "— labelled" in row() and "0 verified" in files.progress.text()
    key(window, Qt.Key_Space)
    qtbot.waitUntil(lambda: "— verified" in row())
    qtbot.waitUntil(lambda: "1 verified" in files.progress.text())
    key(window, Qt.Key_Z, Qt.ControlModifier)
    qtbot.waitUntil(lambda: "— labelled" in row())
    key(window, Qt.Key_Z, Qt.ShiftModifier | Qt.ControlModifier)
    key(window, Qt.Key_S, Qt.ControlModifier)
    qtbot.waitUntil(lambda: "— verified" in row())
    key(window, Qt.Key_Z, Qt.ControlModifier)  # unverified after the save: not yet on disk
    qtbot.waitUntil(lambda: "— labelled" in row())
    assert "0 verified" in files.progress.text()
