"""File Versions (Ctrl+H) lists every kept version of the open image's file (time, boxes,
relations, writer); restoring one changes the document as one undo step and writes nothing
until the user saves."""

from __future__ import annotations

from gui_helpers import draw_box, key
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest
from test_file_list_follows_outside_writers import folder_with_files

from labelimg_rel.formats.voc import read_voc
from labelimg_rel.history import versions


def labels(window) -> list[str]:
    return sorted(b.label for b in window.doc.ann.boxes.values())


def click_row(panel, row: int) -> None:
    item = panel.list.item(row)
    rect = panel.list.visualItemRect(item)
    QTest.mouseClick(panel.list.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())


def test_restoring_a_kept_version_is_one_undo_step_and_the_save_writes_it(make_window,
                                                                           tmp_path, qtbot):
    folder = folder_with_files(tmp_path)
    target = folder / "frame_0001.xml"
    window = make_window(folder)
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_S, Qt.ControlModifier)
    draw_box(window, "ora", (20, 150), (90, 220))
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert [v.boxes for v in versions(str(target))] == [3, 2, 1]  # the first: as found
    key(window, Qt.Key_H, Qt.ControlModifier)
    panel = window.versions.panel
    qtbot.waitUntil(lambda: panel.list.count() == 3)
    rows = [panel.list.item(i).text() for i in range(3)]
    assert "window\n    3 boxes, 0 relations" in rows[0] and "outside\n    1 boxes" in rows[2]
    saved = target.read_bytes()
    steps = window.doc.undo_stack.count()
    click_row(panel, 2)
    qtbot.mouseClick(panel.restore_button, Qt.LeftButton)
    assert labels(window) == ["red container"] and window.doc.is_dirty()
    assert window.doc.undo_stack.count() == steps + 1  # one step
    assert target.read_bytes() == saved  # nothing written yet
    assert len(window.scene.boxes) == 1
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert labels(window) == ["orange container", "red container", "yellow container"]
    assert not window.doc.is_dirty() and len(window.scene.boxes) == 3
    key(window, Qt.Key_Y, Qt.ControlModifier)
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert [b.label for b in read_voc(target).boxes.values()] == ["red container"]
    qtbot.waitUntil(lambda: panel.list.count() == 4)
    assert "window\n    1 boxes" in panel.list.item(0).text()
