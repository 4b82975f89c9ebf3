"""A window open on a folder while another process writes, changes and deletes its label files:
the file list's status, counts and issue counts (hence N) follow within a second, and the frames
show what the files hold when stepped to."""

from __future__ import annotations

import os
import subprocess
import sys

from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.dataset import Status
from labelimg_rel.formats.voc import read_voc, write_voc

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WRITER = os.path.join(HERE, "outside_writer.py")
FOLLOW_MS = 1000  # the promise: within a second
SIZE = (320, 240)
NAMES = [f"frame_{i:04d}.png" for i in range(1, 5)]


def outside(*args: object) -> None:
    """Run the other writer as its own process and wait for it to finish."""
    proc = subprocess.Popen([sys.executable, WRITER, *map(str, args)])
    assert proc.wait(timeout=60) == 0


def write_file(path, name: str, boxes: int, relations: int, label: str = "red container",
               verb: str = "write") -> None:
    outside(verb, path, name, *SIZE, boxes, relations, label)


def folder_with_files(tmp_path):
    """Frames 1, 3, 4 labelled (1 box each), frame 2 unlabelled."""
    from conftest import make_image
    from outside_writer import annotation

    folder = tmp_path / "shared"
    for name in NAMES:
        make_image(folder / name, SIZE)
    for name in (NAMES[0], NAMES[2], NAMES[3]):
        write_voc(annotation(name, *SIZE, 1, 0), folder / name.replace(".png", ".xml"))
    return folder


def info(window, name):
    return window.files_panel.model.infos.get(name)


def test_new_file_for_an_unlabelled_frame_shows_in_the_list_and_on_the_frame(make_window,
                                                                            tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    assert info(window, NAMES[1]).status == Status.NONE
    write_file(folder / "frame_0002.xml", NAMES[1], 4, 12)
    qtbot.waitUntil(lambda: info(window, NAMES[1]).status == Status.ANNOTATED, timeout=FOLLOW_MS)
    assert (info(window, NAMES[1]).boxes, info(window, NAMES[1]).relations) == (4, 12)
    key(window, Qt.Key_D)
    assert window.current == NAMES[1]
    assert (len(window.doc.ann.boxes), len(window.doc.ann.relations)) == (4, 12)
    assert not window.carry.pending  # a frame with a file is never offered carried boxes
    assert window.doc.source_path == str(folder / "frame_0002.xml")


def test_a_changed_file_never_opened_gets_its_new_counts_and_issues_and_n_finds_it(
        make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    key(window, Qt.Key_N)
    assert window.statusBar().currentMessage() == "No other image has issues"
    # Another tool writes two boxes with a label the predicate set does not know.
    write_file(folder / "frame_0003.xml", NAMES[2], 2, 1, "flying saucer")
    qtbot.waitUntil(lambda: info(window, NAMES[2]).boxes == 2, timeout=FOLLOW_MS)
    assert info(window, NAMES[2]).issues == 2  # one unknown_label per box
    key(window, Qt.Key_N)
    assert window.current == NAMES[2]
    assert sorted(b.label for b in window.doc.ann.boxes.values()) == ["flying saucer"] * 2
    assert window.issues_panel.summary.text().startswith("2 issues")


def test_an_in_place_rewrite_as_labelimg_does_is_followed_too(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    write_file(folder / "frame_0004.xml", NAMES[3], 3, 2, verb="inplace")
    qtbot.waitUntil(lambda: info(window, NAMES[3]).boxes == 3, timeout=FOLLOW_MS)
    assert info(window, NAMES[3]).relations == 2


def test_a_deleted_file_makes_its_frame_unlabelled(make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    assert info(window, NAMES[3]).status == Status.ANNOTATED
    outside("delete", folder / "frame_0004.xml")
    qtbot.waitUntil(lambda: info(window, NAMES[3]).status == Status.NONE, timeout=FOLLOW_MS)
    assert "1 / 4" not in window.files_panel.progress.text()
    assert window.files_panel.progress.text().startswith("2 / 4 labelled")
    window.open_image(NAMES[3])
    assert window.doc.ann.boxes == {} and window.doc.source_path is None


def test_where_the_folder_cannot_be_watched_the_periodic_restat_still_follows(
        make_window, tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    watch = window.disk.watch
    watch._watcher.removePaths(watch._watcher.directories())  # as on a mount inotify ignores
    write_file(folder / "frame_0002.xml", NAMES[1], 2, 2)
    qtbot.waitUntil(lambda: info(window, NAMES[1]).boxes == 2, timeout=FOLLOW_MS)


def test_opening_a_frame_reads_its_file_even_before_the_watch_saw_it(make_window, tmp_path):
    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=True)
    window.disk.watch.stop()  # as if the file came a moment ago, before any check ran
    write_file(folder / "frame_0002.xml", NAMES[1], 4, 12)
    key(window, Qt.Key_D)
    assert (len(window.doc.ann.boxes), len(window.doc.ann.relations)) == (4, 12)
    assert not window.carry.pending
    key(window, Qt.Key_D)  # leaving (autosave) writes nothing over it
    assert len(read_voc(folder / "frame_0002.xml").relations) == 12


def test_images_copied_in_or_deleted_are_said_in_the_status_bar(make_window, tmp_path, qtbot):
    from conftest import make_image

    folder = folder_with_files(tmp_path)
    window = make_window(folder)
    make_image(folder / "frame_0009.png", SIZE)
    os.unlink(folder / NAMES[0])  # the open one
    bar = window.statusBar()
    qtbot.waitUntil(lambda: "Image folder changed" in bar.currentMessage(), timeout=FOLLOW_MS)
    qtbot.waitUntil(lambda: "removed" in bar.currentMessage(), timeout=FOLLOW_MS)
    assert "1 image added to the list and 1 removed, frame_0001.png among them (Ctrl+U " \
        "lists the folder anew)" in bar.currentMessage() or \
        "1 removed, frame_0001.png among them" in bar.currentMessage()
