"""The README's promise: with autosave on, closing the window saves the open image's edits
without a question; with it off, closing asks."""

import os

from gui_helpers import Answers, click_box, key
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox

from labelimg_rel.formats.voc import read_voc

CORRECT_FRAME = 5


def _delete_a_box(window) -> str:
    window.open_image(window.dataset.images[CORRECT_FRAME])
    click_box(window, 1)
    key(window, Qt.Key_Delete)
    assert window.doc.is_dirty()
    return os.path.join(window.dataset.save_dir, window.current[:-4] + ".xml")


def test_closing_with_autosave_on_saves_without_asking(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"], autosave=True)
    path = _delete_a_box(window)
    answers = Answers(QMessageBox.Cancel, timeout_s=2.0)  # would answer a question if one came
    window.close()
    assert not window.isVisible() and answers.seen == []
    assert len(read_voc(path).boxes) == 3


def test_closing_with_autosave_off_asks(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"], autosave=False)
    path = _delete_a_box(window)
    answers = Answers(QMessageBox.Cancel)
    window.close()
    assert answers.seen and window.isVisible()  # cancelled: the window stays, nothing written
    assert len(read_voc(path).boxes) == 4
    window.doc.mark_saved()  # let the teardown close it without the question
