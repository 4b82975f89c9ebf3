"""Close always works: when the save on close or image change fails, the user may Retry, Save
As…, Discard changes or Cancel, and nothing in the dataset is changed behind their back.

Tests run as root, so a chmod alone would not stop the write: the target is made read-only 0444
(the atomic writer refuses targets without write bits), or a folder stands where the file or the
save dir should be.
"""

import os
import shutil
import stat

import pytest
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import Answers, key


def snapshot(root) -> dict[str, object]:
    """Every file's bytes and mode, every folder, under ``root`` (but the write lock a save
    takes: ``.labelimg-rel/lock``; the history of what was saved is compared)."""
    out: dict[str, object] = {}
    for folder, dirs, files in os.walk(root):
        for d in dirs:
            if d != ".labelimg-rel":
                out[os.path.relpath(os.path.join(folder, d), root)] = "dir"
        for f in files:
            path = os.path.join(folder, f)
            if f == "lock" and os.path.basename(folder) == ".labelimg-rel":
                continue
            with open(path, "rb") as fh:
                out[os.path.relpath(path, root)] = (fh.read(), stat.S_IMODE(os.stat(path).st_mode))
    return out


def dataset(tmp_path):
    images, labels = tmp_path / "data" / "images", tmp_path / "data" / "labels"
    make_image(images / "a.png", (400, 300))
    make_image(images / "b.png", (400, 300))
    ann = ImageAnnotation(filename="a.png", width=400, height=300)
    ann.add_box("red container", (10, 10, 100, 100))
    labels.mkdir(parents=True)
    write_voc(ann, labels / "a.xml")
    return images, labels


def break_target(how: str, labels) -> None:
    if how == "read_only_file":
        os.chmod(labels / "a.xml", 0o444)
    elif how == "folder_in_the_way":
        os.unlink(labels / "a.xml")
        (labels / "a.xml").mkdir()
    else:  # the save dir became a file
        shutil.rmtree(labels)
        labels.write_bytes(b"not a folder")


def edited_window(make_window, tmp_path, how: str, autosave: bool = True):
    images, labels = dataset(tmp_path)
    window = make_window(images, labels, autosave=autosave)
    assert window.current == "a.png" and len(window.doc.ann.boxes) == 1
    key(window, Qt.Key_Space)  # verify: an edit
    assert window.doc.is_dirty()
    break_target(how, labels)
    return window, snapshot(tmp_path / "data")


HOW = ["read_only_file", "folder_in_the_way", "save_dir_is_a_file"]


@pytest.mark.parametrize("how", HOW)
def test_cancel_keeps_the_window_and_discard_closes_it(make_window, tmp_path, how):
    window, before = edited_window(make_window, tmp_path, how)
    answers = Answers("cancel")
    window.close()
    assert answers.done and window.isVisible() and window.doc.is_dirty()
    [(title, text)] = answers.seen
    assert title == "Save failed" and text.startswith("Your edits to a.png could not be saved: ")
    answers = Answers("discard")
    window.close()
    assert answers.done and not window.isVisible()
    assert snapshot(tmp_path / "data") == before


@pytest.mark.parametrize("how", HOW)
def test_save_as_writes_elsewhere_and_closes(make_window, tmp_path, how):
    window, before = edited_window(make_window, tmp_path, how)
    copy = tmp_path / "rescued.xml"
    answers = Answers("save_as", copy)
    window.close()
    assert answers.done and not window.isVisible(), answers.seen
    ann = read_voc(copy)
    assert ann.verified and [b.label for b in ann.boxes.values()] == ["red container"]
    assert snapshot(tmp_path / "data") == before


def test_retry_tries_again_then_succeeds_once_fixed(make_window, tmp_path):
    window, _ = edited_window(make_window, tmp_path, "read_only_file")
    answers = Answers("retry", "cancel")  # still broken: asked again
    window.close()
    assert answers.done and window.isVisible()
    assert [t for t, _ in answers.seen] == ["Save failed", "Save failed"]
    labels = tmp_path / "data" / "labels"
    answers = Answers("retry", lambda: os.chmod(labels / "a.xml", 0o644), "retry")
    key(window, Qt.Key_D)  # the same dialog on image change; fixed meanwhile, Retry writes
    assert answers.done and window.current == "b.png"
    assert len(answers.seen) == 2 and read_voc(labels / "a.xml").verified


def test_image_change_cancel_stays_and_discard_moves_on(make_window, tmp_path):
    window, before = edited_window(make_window, tmp_path, "read_only_file")
    answers = Answers("cancel")
    key(window, Qt.Key_D)
    assert answers.done and window.current == "a.png" and window.doc.is_dirty()
    answers = Answers("discard")
    key(window, Qt.Key_D)
    assert answers.done and window.current == "b.png"
    assert snapshot(tmp_path / "data") == before


def test_autosave_off_close_save_then_failure_still_lets_you_go(make_window, tmp_path):
    window, before = edited_window(make_window, tmp_path, "read_only_file", autosave=False)
    answers = Answers(QMessageBox.Save, "discard")
    window.close()
    assert answers.done and not window.isVisible()
    assert [t for t, _ in answers.seen] == ["Unsaved changes", "Save failed"]
    assert snapshot(tmp_path / "data") == before


def test_ctrl_s_failure_is_reported_and_the_edits_stay(make_window, tmp_path):
    window, before = edited_window(make_window, tmp_path, "read_only_file")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert "read-only" in window.last_error and window.doc.is_dirty()
    for box in [w for w in window.findChildren(QMessageBox) if w.isVisible()]:
        box.accept()
    assert snapshot(tmp_path / "data") == before
    window.doc.mark_saved()
