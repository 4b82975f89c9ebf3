"""Undo no longer dies with the image switch: back on an image, Ctrl+Z undoes what was done
there before leaving, as long as its file is still the version the window saved."""

from __future__ import annotations

from gui_helpers import draw_box, key
from PyQt5.QtCore import Qt
from test_file_list_follows_outside_writers import NAMES, folder_with_files, write_file

from labelimg_rel.formats.voc import read_voc


def labels(window) -> list[str]:
    return sorted(b.label for b in window.doc.ann.boxes.values())


def test_ctrl_z_after_coming_back_undoes_the_box_drawn_before_leaving(make_window, tmp_path):
    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=True)
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_D)  # autosaved, then the next frame
    assert window.current == NAMES[1]
    draw_box(window, "ora", (20, 20), (90, 90))
    key(window, Qt.Key_A)
    assert window.current == NAMES[0] and labels(window) == ["red container",
                                                             "yellow container"]
    assert "undo history is back" in window.statusBar().currentMessage()
    assert not window.doc.is_dirty()
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert labels(window) == ["red container"] and window.doc.is_dirty()
    key(window, Qt.Key_Y, Qt.ControlModifier)  # redo works on the returned history too
    assert labels(window) == ["red container", "yellow container"]
    assert not window.doc.is_dirty()  # back at the saved state
    key(window, Qt.Key_Z, Qt.ControlModifier)
    key(window, Qt.Key_S, Qt.ControlModifier)  # the undone box is gone from the file too
    assert [b.label for b in read_voc(folder / "frame_0001.xml").boxes.values()] == [
        "red container"]
    key(window, Qt.Key_D)
    key(window, Qt.Key_Z, Qt.ControlModifier)  # frame 2's own history
    assert labels(window) == []


def test_no_history_comes_back_when_the_file_changed_meanwhile(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=True)
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_D)
    write_file(folder / "frame_0001.xml", NAMES[0], 3, 2)  # another writer, while away
    key(window, Qt.Key_A)
    assert len(window.doc.ann.boxes) == 3
    assert window.doc.undo_stack.count() == 0  # that history was of a version now gone
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert len(window.doc.ann.boxes) == 3 and not window.doc.is_dirty()


def test_discarded_edits_are_not_shown_as_saved_on_return(make_window, tmp_path):
    from gui_helpers import Answers
    from PyQt5.QtWidgets import QMessageBox

    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=False)
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_S, Qt.ControlModifier)
    draw_box(window, "ora", (20, 150), (90, 220))
    answers = Answers(QMessageBox.Discard)
    key(window, Qt.Key_D)
    assert answers.done and window.current == NAMES[1]
    key(window, Qt.Key_A)
    assert labels(window) == ["red container", "yellow container"]  # what the file holds
    assert not window.doc.is_dirty()
