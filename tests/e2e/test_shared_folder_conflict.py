"""Two annotators, one folder: a save never silently overwrites what the other saved meanwhile.

Two real windows open the same image; A edits and saves, then B edits and saves. B is asked, and
each answer does what it says, checked on disk.
"""

import os
from pathlib import Path

from PyQt5.QtCore import Qt

from labelimg_rel.formats.reference import read_reference
from labelimg_rel.formats.voc import read_voc
from tests.conftest import make_image
from tests.gui_helpers import Answers, draw_box, key


def shared_folder(tmp_path) -> Path:
    folder = tmp_path / "shared"
    make_image(folder / "a.png", (400, 300))
    make_image(folder / "b.png", (400, 300))
    return folder


def a_saved_b_edited(make_window, tmp_path):
    """A and B open a.png; A draws a red box and saves; B draws a yellow box (unsaved)."""
    folder = shared_folder(tmp_path)
    a, b = make_window(folder), make_window(folder)
    assert a.current == b.current == "a.png"
    draw_box(a, "red")
    key(a, Qt.Key_S, Qt.ControlModifier)
    target = folder / "a.xml"
    theirs = target.read_bytes()
    assert [x.label for x in read_voc(target).boxes.values()] == ["red container"]
    draw_box(b, "yel", (200, 100), (300, 200))
    assert b.doc.is_dirty()
    return a, b, target, theirs


def labels_in(path) -> list[str]:
    return sorted(x.label for x in read_voc(path).boxes.values())


def test_keep_mine_replaces_their_file_after_asking(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    # A goes on editing (a clean A would simply follow the disk when B's save lands).
    draw_box(a, "ora", (250, 20), (330, 80))
    answers = Answers("keep_mine")
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert answers.done
    [(title, text)] = answers.seen
    assert title == "File changed on disk" and "changed by someone else" in text.splitlines()[0]
    assert labels_in(target) == ["yellow container"] and not b.doc.is_dirty()
    # A is now the one whose file changed underneath: A is asked too, and Cancel writes nothing.
    mine = target.read_bytes()
    answers = Answers("cancel")
    key(a, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and target.read_bytes() == mine and a.doc.is_dirty()
    a.doc.mark_saved()  # leave the fixture's close nothing to ask


def test_load_theirs_drops_my_edits_and_shows_their_file(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    answers = Answers("load_theirs")
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and "DROP your edits" in answers.seen[0][1]
    assert target.read_bytes() == theirs
    assert [x.label for x in b.doc.ann.boxes.values()] == ["red container"]
    assert not b.doc.is_dirty() and b.current == "a.png"
    # B can go on from their version without being asked again.
    draw_box(b, "yel", (200, 100), (300, 200))
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert labels_in(target) == ["red container", "yellow container"]


def test_save_mine_as_writes_elsewhere_and_leaves_theirs(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    copy = tmp_path / "elsewhere" / "a-mine.xml"
    copy.parent.mkdir()
    before = sorted(os.listdir(target.parent))
    answers = Answers("save_as", copy)
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert answers.done, answers.seen
    assert target.read_bytes() == theirs and sorted(os.listdir(target.parent)) == before
    assert labels_in(copy) == ["yellow container"]
    assert str(copy) in b.statusBar().currentMessage()
    b.doc.mark_saved()


def test_cancel_writes_nothing_and_keeps_my_edits(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    answers = Answers("cancel")
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert answers.done
    assert target.read_bytes() == theirs
    assert b.doc.is_dirty() and b.current == "a.png"
    assert [x.label for x in b.doc.ann.boxes.values()] == ["yellow container"]
    b.doc.mark_saved()


def test_autosave_on_image_change_asks_too(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    answers = Answers("cancel")
    key(b, Qt.Key_D)
    assert answers.done and b.current == "a.png"  # cancelled: stays, nothing written
    assert target.read_bytes() == theirs
    answers = Answers("keep_mine")
    key(b, Qt.Key_D)
    assert answers.done and b.current == "b.png"
    assert labels_in(target) == ["yellow container"]
    assert not os.path.exists(target.parent / "b.xml")


def test_close_asks_and_save_mine_as_keeps_both(make_window, tmp_path):
    a, b, target, theirs = a_saved_b_edited(make_window, tmp_path)
    copy = tmp_path / "b-version.xml"
    answers = Answers("save_as", copy)
    b.close()
    assert answers.done and not b.isVisible()
    assert target.read_bytes() == theirs and labels_in(copy) == ["yellow container"]
    assert sorted(os.listdir(target.parent)) == [".labelimg-rel", "a.png", "a.xml", "b.png"]


def test_save_mine_as_in_a_reference_folder_writes_reference_json(make_window, tmp_path):
    folder = shared_folder(tmp_path)
    a, b = make_window(folder), make_window(folder)
    for w in (a, b):
        w.acts.reference_format.trigger()
    assert a.dataset.save_format == b.dataset.save_format == "reference"
    draw_box(a, "red")
    key(a, Qt.Key_S, Qt.ControlModifier)
    target = folder / "a.json"
    theirs = target.read_bytes()
    draw_box(b, "yel", (200, 100), (300, 200))
    copy = tmp_path / "elsewhere" / "a-mine.json"
    copy.parent.mkdir()
    answers = Answers("save_as", copy)
    key(b, Qt.Key_S, Qt.ControlModifier)
    assert answers.done, answers.seen
    assert target.read_bytes() == theirs and not (folder / "a.xml").exists()
    [entry] = read_reference(copy, [str(folder)])
    assert [x.label for x in entry.boxes.values()] == ["yellow container"]
    b.doc.mark_saved()
