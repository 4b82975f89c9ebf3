"""A file that repeats an identical relation opens with each relation once (not read-only), the
Issues dock says so, and its Fix makes that one undo step that the save writes."""

from __future__ import annotations

import re

from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc


def test_a_repeated_relation_is_shown_once_and_fixed_with_one_action(make_window, tmp_path,
                                                                    qtbot):
    from conftest import make_image
    from outside_writer import annotation

    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    target = folder / "a.xml"
    write_voc(annotation("a.png", 400, 300, 2, 2), target)
    text = target.read_text(encoding="utf-8")
    first = re.search(r"<relation>.*?</relation>", text, re.S).group(0)
    target.write_text(text.replace(first, first + first.replace("<id>1</id>", "<id>7</id>")),
                      encoding="utf-8")
    assert target.read_text(encoding="utf-8").count("<relation>") == 3
    window = make_window(folder)
    assert not window.doc.read_only and len(window.doc.ann.relations) == 2
    panel = window.issues_panel
    assert panel.issues[0].kind == "duplicate relation" and panel.fix_button.isVisible()
    assert "kept once" in panel.issues[0].message
    assert "a.xml repeats 1 identical relation: shown once" in window.statusBar().currentMessage()
    qtbot.mouseClick(panel.fix_button, Qt.LeftButton)
    assert window.doc.is_dirty() and window.doc.undo_stack.count() == 1
    assert not panel.fix_button.isVisible()
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert panel.issues[0].kind == "duplicate relation" and not window.doc.is_dirty()
    key(window, Qt.Key_Y, Qt.ControlModifier)
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert target.read_text(encoding="utf-8").count("<relation>") == 2
