"""LabelImg's save drops our relations and ids: the window says so (status bar and Issues dock)
and one action puts them back onto the matching boxes, as one undo step, reported per box."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest
from gui_helpers import click_box, key
from PyQt5.QtCore import Qt
from test_file_list_follows_outside_writers import FOLLOW_MS

from labelimg_rel.formats.voc import read_voc, write_voc

pytest.importorskip("libs.pascal_voc_io", reason="LabelImg is in the [interop] extra")

# What LabelImg 1.8.6 does on Ctrl+S / Space: read the shapes, write them with its own writer
# (here one box also nudged by 3 px, as a user of LabelImg might).
LABELIMG_SAVE = textwrap.dedent("""
    import sys
    from libs.pascal_voc_io import PascalVocReader, PascalVocWriter
    path, image = sys.argv[1], sys.argv[2]
    shapes = PascalVocReader(path).get_shapes()
    writer = PascalVocWriter("img", "a.png", [300, 400, 3], local_img_path=image)
    for i, (label, points, _c1, _c2, difficult) in enumerate(shapes):
        (x1, y1), (x2, y2) = points[0], points[2]
        shift = 3 if i == 1 else 0
        writer.add_bnd_box(x1 + shift, y1, x2 + shift, y2, label, difficult)
    writer.save(path)
""")


def labelimg_saves(path, image) -> None:
    proc = subprocess.Popen([sys.executable, "-c", LABELIMG_SAVE, str(path), str(image)])
    assert proc.wait(timeout=60) == 0


def test_relations_labelimg_stripped_come_back_with_one_action(make_window, tmp_path, qtbot):
    from conftest import make_image
    from outside_writer import annotation

    folder = tmp_path / "img"
    image = make_image(folder / "a.png", (400, 300))
    target = folder / "a.xml"
    write_voc(annotation("a.png", 400, 300, 3, 4), target)
    window = make_window(folder)
    click_box(window, 3)
    click_box(window, 1)
    key(window, Qt.Key_2)  # 3 right of 1: the fifth relation, drawn in the window
    key(window, Qt.Key_S, Qt.ControlModifier)
    ours = read_voc(target)
    assert len(ours.relations) == 5

    labelimg_saves(target, image)
    assert "<relation>" not in target.read_text(encoding="utf-8")
    qtbot.waitUntil(lambda: window.repairs.lost is not None, timeout=FOLLOW_MS)
    assert window.doc.ann.relations == {}  # the window shows the file as it now is
    message = window.statusBar().currentMessage()
    assert "saved by another tool without relations: 5 relations can be restored" in message
    panel = window.issues_panel
    assert panel.issues[0].kind == "relations_lost" and panel.fix_button.isVisible()
    window.versions.show()  # LabelImg's bytes are not among the kept versions, and it says so
    assert "file on disk now is none of them" in window.versions.panel.note.text()

    steps = window.doc.undo_stack.count()
    qtbot.mouseClick(panel.fix_button, Qt.LeftButton)
    ann = window.doc.ann
    assert window.doc.undo_stack.count() == steps + 1 and window.doc.is_dirty()
    assert sorted(r.key for r in ann.relations.values()) == sorted(
        r.key for r in ours.relations.values())
    assert ann.boxes[2].xmin == ours.boxes[2].xmin + 3  # LabelImg's move is kept
    report = window.repairs.last_report
    assert len(report) == 3 and all("= kept #" in line for line in report)
    assert not panel.fix_button.isVisible()

    key(window, Qt.Key_Z, Qt.ControlModifier)  # the restore is one step
    assert window.doc.ann.relations == {} and panel.issues[0].kind == "relations_lost"
    key(window, Qt.Key_Y, Qt.ControlModifier)
    key(window, Qt.Key_S, Qt.ControlModifier)
    back = read_voc(target)
    assert sorted(r.key for r in back.relations.values()) == sorted(
        r.key for r in ours.relations.values())
    from libs.pascal_voc_io import PascalVocReader

    assert len(PascalVocReader(str(target)).get_shapes()) == 3  # LabelImg still reads it
    window.repairs.report_box and window.repairs.report_box.close()
