"""The open image's file changed on disk: without unsaved edits the window reloads it and says
so; with edits it keeps them, says so, and the save asks whose version wins (no save replaces
bytes the window did not load without the question)."""

from __future__ import annotations

from gui_helpers import Answers, draw_box, key
from PyQt5.QtCore import Qt
from test_file_list_follows_outside_writers import (
    FOLLOW_MS,
    NAMES,
    folder_with_files,
    info,
    outside,
    write_file,
)

from labelimg_rel.formats.voc import read_voc


def labels(window) -> list[str]:
    return sorted(b.label for b in window.doc.ann.boxes.values())


def test_a_clean_open_image_is_reloaded_when_its_file_changes(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    assert window.current == NAMES[0] and len(window.doc.ann.boxes) == 1
    write_file(folder / "frame_0001.xml", NAMES[0], 4, 12)
    qtbot.waitUntil(lambda: len(window.doc.ann.boxes) == 4, timeout=FOLLOW_MS)
    assert len(window.doc.ann.relations) == 12 and len(window.scene.boxes) == 4
    assert "changed on disk" in window.statusBar().currentMessage()
    assert "reloaded" in window.statusBar().currentMessage()
    assert not window.doc.is_dirty()
    qtbot.waitUntil(lambda: info(window, NAMES[0]).boxes == 4, timeout=FOLLOW_MS)


def test_a_file_created_for_the_open_unlabelled_frame_is_shown(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    window.open_image(NAMES[1])
    assert window.doc.ann.boxes == {}
    write_file(folder / "frame_0002.xml", NAMES[1], 4, 12)
    qtbot.waitUntil(lambda: len(window.doc.ann.boxes) == 4, timeout=FOLLOW_MS)
    assert window.doc.source_path == str(folder / "frame_0002.xml")


def test_edits_are_kept_when_the_file_changes_and_the_save_asks(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    draw_box(window, "yel", (150, 100), (250, 200))
    assert window.doc.is_dirty()
    target = folder / "frame_0001.xml"
    write_file(target, NAMES[0], 4, 12)
    qtbot.waitUntil(lambda: "edits are kept" in window.statusBar().currentMessage(),
                    timeout=FOLLOW_MS)
    assert labels(window) == ["red container", "yellow container"]  # mine, not reloaded
    theirs = target.read_bytes()
    answers = Answers("cancel")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and answers.seen[0][0] == "File changed on disk"
    assert target.read_bytes() == theirs and window.doc.is_dirty()
    answers = Answers("load_theirs")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and len(window.doc.ann.boxes) == 4 and not window.doc.is_dirty()


def test_a_file_deleted_under_unsaved_edits_is_a_conflict_too(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    draw_box(window, "yel", (150, 100), (250, 200))
    target = folder / "frame_0001.xml"
    outside("delete", target)
    qtbot.waitUntil(lambda: "edits are kept" in window.statusBar().currentMessage(),
                    timeout=FOLLOW_MS)
    answers = Answers("cancel")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and answers.seen[0][0] == "File changed on disk"
    assert not target.exists()
    answers = Answers("keep_mine")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and target.exists() and not window.doc.is_dirty()


def test_the_windows_own_save_is_not_taken_for_a_change(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_S, Qt.ControlModifier)
    qtbot.wait(400)  # longer than the debounce: the watch has seen our own write
    window.disk.watch.check_now()
    assert window.disk.reloads == 0 and "changed on disk" not in \
        window.statusBar().currentMessage()
    draw_box(window, "ora", (20, 150), (90, 220))
    key(window, Qt.Key_S, Qt.ControlModifier)  # no question: nobody else wrote
    assert not window.doc.is_dirty()


def test_a_file_created_under_unsaved_edits_asks_before_the_autosave(make_window, tmp_path,
                                                                     qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=True)
    window.open_image(NAMES[1])  # unlabelled
    draw_box(window, "yel", (150, 100), (250, 200))
    target = folder / "frame_0002.xml"
    write_file(target, NAMES[1], 4, 12)
    qtbot.waitUntil(lambda: "edits are kept" in window.statusBar().currentMessage(),
                    timeout=FOLLOW_MS)
    answers = Answers("cancel")
    key(window, Qt.Key_D)
    assert answers.done and answers.seen[0][0] == "File changed on disk"
    assert window.current == NAMES[1] and len(read_voc(target).relations) == 12
    window.doc.mark_saved()
