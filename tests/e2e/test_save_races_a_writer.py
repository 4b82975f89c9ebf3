"""A writer rewrites the open image's file every few milliseconds (through our locked writer)
while the user edits and saves again and again: no save replaces a version the window never
saw. A save either finds the file as loaded and replaces it in one locked step, or asks (answered
Load theirs here, so the window goes on from their version)."""

from __future__ import annotations

import subprocess
import sys

from gui_helpers import click_box, key
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtWidgets import QAbstractButton, QApplication, QMessageBox
from test_file_list_follows_outside_writers import WRITER

from labelimg_rel.formats.voc import write_voc

RACE_S, EVERY_MS, BURST, PAUSE_MS = 6, 2, 6, 80


class LoadTheirsWhenAsked:
    """Answers every conflict question with Load theirs, as soon as it is open."""

    def __init__(self) -> None:
        self.asked = 0
        self.unexpected: list[str] = []
        self.timer = QTimer()
        self.timer.timeout.connect(self._look)
        self.timer.start(5)

    def _look(self) -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, QMessageBox) or not dlg.isVisible():
            return
        button = dlg.findChild(QAbstractButton, "load_theirs")
        if button is None:
            self.unexpected.append(dlg.windowTitle())
            dlg.reject()
            return
        self.asked += 1
        button.click()


def test_no_save_replaces_a_version_the_window_never_saw(make_window, tmp_path, qtbot):
    from conftest import make_image
    from outside_writer import annotation

    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    target = folder / "a.xml"
    write_voc(annotation("a.png", 400, 300, 1, 0, "r0"), target)
    window = make_window(folder, autosave=False)
    log = tmp_path / "race.log"
    racer = subprocess.Popen([sys.executable, WRITER, *map(str, (
        "race", target, "a.png", 400, 300, RACE_S, EVERY_MS, BURST, PAUSE_MS, log))])
    answers = LoadTheirsWhenAsked()
    quiet = 0
    try:
        while racer.poll() is None:
            ann = window.doc.ann
            if ann is None or not ann.boxes:
                qtbot.wait(2)
                continue
            click_box(window, next(iter(ann.boxes)))
            key(window, Qt.Key_Right)  # nudge: an edit
            if not window.doc.is_dirty():
                continue  # reloaded between the click and the key: nothing to save
            asked = answers.asked
            key(window, Qt.Key_S, Qt.ControlModifier)
            if answers.asked == asked and not window.doc.is_dirty():
                quiet += 1  # saved without a question
    finally:
        racer.wait(timeout=60)
        answers.timer.stop()
    assert racer.returncode == 0 and not answers.unexpected
    # Each line: the racer's version k and the labels of the file it replaced. Our writer's
    # versions carry the label of the racer version they were made from; any save of the
    # window that replaced a newer version than it had read shows as an older label here.
    unseen = []
    for line in log.read_text(encoding="utf-8").splitlines():
        k, labels = line.split(" ", 1)
        if labels != f"r{int(k) - 1}":
            unseen.append(line)
    assert not unseen, unseen[:5]
    assert quiet > 0 and answers.asked > 0, (quiet, answers.asked)  # both paths were taken
