"""File → Save in YOLO Format: the folder is saved as LabelImg's ``<stem>.txt`` + ``classes.txt``
(read back here with LabelImg's own YoloReader), remembered per folder. A frame with relations
saves its boxes; the relations go to the folder's history as ``<stem>.xml``, the status bar says
so on every such save and a non-modal box explains it once per folder; the canvas then shows
what the file holds; opened again later, the frame says where they are and Edit menu puts them
back as one undo step."""

import os

import pytest
from conftest import make_image
from gui_helpers import click_box, draw_box, key
from PyQt5.QtCore import Qt
from PyQt5.QtGui import QImage
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import read_voc
from labelimg_rel.history import versions

yolo_io = pytest.importorskip("libs.yolo_io", reason="LabelImg is in the [interop] extra")


def _folder(tmp_path):
    folder = tmp_path / "img"
    for name in ("a.png", "b.png"):
        make_image(folder / name, (400, 300))
    (folder / "classes.txt").write_text("plate\nbowl\n")  # LabelImg's list: its order stays
    return folder


def _labelimg_reads(folder, stem):
    reader = yolo_io.YoloReader(str(folder / f"{stem}.txt"), QImage(str(folder / f"{stem}.png")))
    return [(label, (pts[0][0], pts[0][1], pts[2][0], pts[2][1]))
            for label, pts, _c1, _c2, _d in reader.get_shapes()]


def _ours(window):
    return [(b.label, b.rect) for b in window.doc.ann.boxes.values()]


def _same_boxes(theirs, ours):
    """LabelImg rounds its fractions its own way: one pixel either way is the same box."""
    assert [lab for lab, _ in theirs] == [lab for lab, _ in ours]
    for (_, a), (_, b) in zip(theirs, ours, strict=True):
        assert max(abs(p - q) for p, q in zip(a, b, strict=True)) <= 1, (a, b)


def to_yolo(window):
    window.yolo_format.action.trigger()
    assert window.dataset.save_format == "yolo" and window.yolo_format.action.isChecked()
    assert not window.acts.reference_format.isChecked()
    assert "Format: YOLO" in window.session.label.text()


def ctrl_s(window):
    key(window, Qt.Key_S, Qt.ControlModifier)


def test_a_yolo_folder_saves_labelimg_files_and_keeps_relations_in_the_history(
        make_window, tmp_path):
    folder = _folder(tmp_path)
    window = make_window(folder)
    to_yolo(window)

    draw_box(window, "cup")  # frame a: boxes only, nothing to keep aside
    ctrl_s(window)
    assert not window.doc.is_dirty()
    _same_boxes(_labelimg_reads(folder, "a"), _ours(window))
    assert (folder / "classes.txt").read_text() == "plate\nbowl\ncup\n"
    assert not (folder / "a.xml").exists() and versions(str(folder / "a.xml")) == []
    assert window.yolo_format.box is None and window.saver.last_warnings == []

    key(window, Qt.Key_D)
    assert window.current == "b.png"
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # left of
    assert len(window.doc.ann.relations) >= 1
    n = len(window.doc.ann.relations)
    ctrl_s(window)
    assert not window.doc.is_dirty()
    _same_boxes(_labelimg_reads(folder, "b"), _ours(window))
    assert [line.split()[0] for line in (folder / "b.txt").read_text().splitlines()] == [
        "2", "0"]
    said = window.statusBar().currentMessage()
    assert f"{n} relation(s)" in said and "kept in the history as b.xml" in said, said
    kept = versions(str(folder / "b.xml"))
    assert [(v.boxes, v.relations) for v in kept] == [(2, n)]
    assert not (folder / "b.xml").exists()  # the .txt alone is the folder's file
    box = window.yolo_format.box
    assert box is not None and box.isVisible() and not box.isModal()
    assert QApplication.activeModalWidget() is None  # annotating goes on
    assert "history" in box.informativeText() and f"{n} relation(s)" in box.informativeText()
    box.close()
    info = window.files_panel.model.infos["b.png"]
    assert (info.boxes, info.relations) == (2, 0)  # what the .txt holds, not the document

    # Back on b: no conflict, nothing asked; the canvas shows what b.txt holds, as right
    # after the save, and the kept relations are offered back.
    key(window, Qt.Key_A)
    key(window, Qt.Key_D)
    assert window.current == "b.png" and window.doc.source_path == str(folder / "b.txt")
    assert QApplication.activeModalWidget() is None
    assert not window.doc.is_dirty() and window.doc.ann.relations == {}
    assert window.yolo_format.restore.isEnabled()

    key(window, Qt.Key_Space)  # verify, save again: said in the status bar, no second box
    ctrl_s(window)
    assert window.yolo_format.box is None
    assert "the verified flag" in window.statusBar().currentMessage()
    assert len(versions(str(folder / "b.xml"))) == 2


def test_the_yolo_choice_is_remembered_per_folder_and_excludes_the_others(make_window, tmp_path):
    folder = _folder(tmp_path)
    window = make_window(folder)
    to_yolo(window)
    window.close()
    again = make_window(folder)
    assert again.dataset.save_format == "yolo" and again.yolo_format.action.isChecked()
    again.acts.reference_format.trigger()  # the formats exclude each other
    assert again.dataset.save_format == "reference"
    assert not again.yolo_format.action.isChecked() and "Format: JSON" in again.session.label.text()
    again.yolo_format.action.trigger()
    assert again.dataset.save_format == "yolo" and not again.acts.reference_format.isChecked()
    again.yolo_format.action.trigger()  # off: VOC
    assert again.dataset.save_format == "voc" and not again.yolo_format.action.isChecked()
    assert "Format:" not in again.session.label.text()
    draw_box(again, "cup")
    ctrl_s(again)
    assert os.path.exists(folder / "a.xml") and not os.path.exists(folder / "a.txt")


def test_a_yolo_frame_opened_later_says_where_its_relations_are_kept(make_window, tmp_path):
    folder = _folder(tmp_path)
    window = make_window(folder)
    to_yolo(window)
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    n = len(window.doc.ann.relations)
    ctrl_s(window)
    assert not window.doc.is_dirty()
    window.close()

    again = make_window(folder)  # a new session: the .txt alone, no relations shown
    assert again.current == "a.png" and again.doc.ann.relations == {}
    said = again.statusBar().currentMessage()
    index = versions(str(folder / "a.xml"))[0].index
    assert f"{n} relation(s) of this image are kept in the history as a.xml" in said, said
    assert f"--restore {index}" in said


def test_a_folder_switched_back_to_voc_gets_the_kept_relations_back(make_window, tmp_path):
    folder = _folder(tmp_path)
    window = make_window(folder)
    to_yolo(window)
    assert not window.yolo_format.restore.isEnabled()  # nothing kept yet
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    triples = sorted(r.key for r in window.doc.ann.relations.values())
    ctrl_s(window)
    window.yolo_format.action.trigger()  # back to VOC: a.txt still is the file shown
    window.close()

    again = make_window(folder)
    assert again.dataset.save_format == "voc"
    assert again.doc.source_path == str(folder / "a.txt") and again.doc.ann.relations == {}
    assert "can come back" in again.statusBar().currentMessage()
    assert again.yolo_format.restore.isEnabled()
    again.yolo_format.restore.trigger()
    assert sorted(r.key for r in again.doc.ann.relations.values()) == triples
    assert again.doc.is_dirty() and not again.yolo_format.restore.isEnabled()
    key(again, Qt.Key_Z, Qt.ControlModifier)  # one undo step
    assert again.doc.ann.relations == {}
    key(again, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    ctrl_s(again)
    saved = read_voc(folder / "a.xml")
    assert sorted(r.key for r in saved.relations.values()) == triples
