"""Carry-forward is never offered on, nor accepted over, a frame that has an annotation file:
when another program writes the frame's file while carried boxes are pending, the offer goes
and the frame shows the file; Space then verifies their labels, it does not write carried ones."""

from __future__ import annotations

from gui_helpers import key
from PyQt5.QtCore import Qt
from test_file_list_follows_outside_writers import (
    FOLLOW_MS,
    NAMES,
    folder_with_files,
    write_file,
)

from labelimg_rel.formats.voc import read_voc


def test_a_file_written_while_carried_boxes_are_pending_replaces_the_offer(make_window,
                                                                          tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    window = make_window(folder, autosave=True)
    key(window, Qt.Key_D)
    assert window.current == NAMES[1] and window.carry.pending  # frame 2 has no file
    write_file(folder / "frame_0002.xml", NAMES[1], 4, 12)
    qtbot.waitUntil(lambda: len(window.doc.ann.boxes) == 4, timeout=FOLLOW_MS)
    assert not window.carry.pending and len(window.scene.boxes) == 4
    key(window, Qt.Key_Space)  # now a plain verify of what the file holds
    assert window.current == NAMES[1] and window.doc.ann.verified
    key(window, Qt.Key_S, Qt.ControlModifier)
    saved = read_voc(folder / "frame_0002.xml")
    assert (len(saved.boxes), len(saved.relations), saved.verified) == (4, 12, True)
