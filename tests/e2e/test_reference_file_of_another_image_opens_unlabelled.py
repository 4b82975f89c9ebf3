"""A.json holding only B.jpg's entry is no annotation of A: the window shows A unlabelled, says
which entries the file holds, and saving A leaves that file as it was."""

from __future__ import annotations

import json

from gui_helpers import draw_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import read_voc


def test_a_reference_file_with_only_another_images_entry_opens_unlabelled(make_window,
                                                                          tmp_path, qtbot):
    from conftest import make_image

    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    make_image(folder / "b.png", (400, 300))
    entry = {"image": "b.png", "annotations": [
        {"label": "red container", "coordinates": {"x": 60, "y": 60, "width": 40, "height": 40}}],
        "predicates": []}
    (folder / "a.json").write_text(json.dumps([entry]), encoding="utf-8")
    theirs = (folder / "a.json").read_bytes()
    window = make_window(folder)
    assert window.current == "a.png" and window.doc.ann.boxes == {}
    panel = window.issues_panel
    qtbot.waitUntil(lambda: bool(panel.issues))  # the docks follow the frame's first paint
    assert panel.issues[0].kind == "no_entry" and "b.png" in panel.issues[0].message
    assert not panel.fix_button.isVisible()
    draw_box(window, "yel", (150, 100), (250, 200))
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert [b.label for b in read_voc(folder / "a.xml").boxes.values()] == ["yellow container"]
    assert (folder / "a.json").read_bytes() == theirs
