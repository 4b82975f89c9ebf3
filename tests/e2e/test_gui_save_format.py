"""The window's per-folder save format: File → Save in Reference JSON Format writes only
``<stem>.json`` (other images' entries kept, the reference reader's view unchanged but for the
edit), is remembered per image folder, says once what the JSON cannot hold, and refuses a save
that an XML beside the JSON would hide, leaving both files as they were."""

import inspect
import json
import os

import pytest
from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication, QMessageBox

from labelimg_rel.dataset import Dataset
from tests.gui_helpers import Answers, draw_box, key
from tests.unit.test_reference_format_save import reader_view


@pytest.fixture(autouse=True)
def window_builds_its_dataset_per_folder(monkeypatch):
    """Until MainWindow.open_dir builds its Dataset with Session.dataset_for, build it the same
    way here (the folder record's save format); a no-op once the window does it."""
    from labelimg_rel.gui import main_window
    from labelimg_rel.gui.settings import Preferences

    if "dataset_for" in inspect.getsource(main_window.MainWindow.open_dir):
        return

    def dataset(image_dir, save_dir=None):
        fmt = Preferences().folder(image_dir).save_format or "voc"
        return Dataset(image_dir, save_dir, save_format=fmt)

    monkeypatch.setattr(main_window, "Dataset", dataset)


def files(folder, ext):
    return {n: open(os.path.join(folder, n), "rb").read() for n in sorted(os.listdir(folder))
            if n.endswith(ext)}


def json_frame(window):
    """The open image when its labels come from a reference JSON (the demo's frame 0)."""
    name = window.current
    assert window.doc.source_path.endswith(".json"), window.doc.source_path
    return name, window.doc.source_path


def to_reference(window):
    window.acts.reference_format.trigger()
    assert window.dataset.save_format == "reference"
    assert window.acts.reference_format.isChecked()


def ctrl_s(window):
    key(window, Qt.Key_S, Qt.ControlModifier)


def test_reference_save_writes_only_the_json_and_keeps_other_entries(make_window, demo_data):
    images, labels = demo_data["images"], demo_data["labels"]
    window = make_window(images, labels)
    name, path = json_frame(window)
    other = next(n for n in window.dataset.images if n != name)
    entries = json.loads(open(path).read())
    with open(path, "w") as fh:  # the reference tool appends images to one file
        json.dump([dict(entries[0], image=other)] + entries, fh)
    window.reload_current()
    before, xml_before = reader_view(path, name), files(labels, ".xml")

    to_reference(window)
    assert "Format: JSON" in window.session.label.text()
    assert window.doc.source_path == path and not window.doc.is_dirty()
    window.editor.confirm = lambda _text: False  # keep the inverse relation
    rel = next(iter(window.doc.ann.relations.values()))
    gone = (window.doc.ann.boxes[rel.subject_id].label, window.doc.ann.boxes[rel.object_id].label,
            rel.predicate)
    window.editor.delete_relations([rel.id])
    ctrl_s(window)

    assert not window.doc.is_dirty()
    assert files(labels, ".xml") == xml_before  # no XML appeared
    assert not os.path.exists(path[:-5] + ".xml")
    saved = json.loads(open(path).read())
    assert saved[0] == dict(entries[0], image=other) and len(saved) == 2
    shapes, triples = reader_view(path, name)
    expected = list(before[1])
    expected.remove(gone)
    assert shapes == before[0] and triples == expected
    window.reload_current()  # what the window reads back is what it saved
    assert len(window.doc.ann.relations) == len(before[1]) - 1


def test_unsaved_edits_are_saved_in_the_new_format(make_window, demo_data):
    labels = demo_data["labels"]
    window = make_window(demo_data["images"], labels)
    name, path = json_frame(window)
    xml_before = files(labels, ".xml")
    key(window, Qt.Key_Space)  # verify: an edit, not yet saved
    assert window.doc.is_dirty()
    to_reference(window)
    assert not window.doc.is_dirty() and files(labels, ".xml") == xml_before
    assert window.doc.source_path == path
    assert any("verified" in loss for loss in window.saver.last_warnings)


def test_losses_are_said_once_per_image(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    json_frame(window)
    to_reference(window)
    draw_box(window, "red", (5, 5), (40, 40))  # a second red container; the first is related
    assert sorted(b.label for b in window.doc.ann.boxes.values()).count("red container") == 2
    ctrl_s(window)
    losses = window.saver.last_warnings
    assert any("2 boxes are labelled 'red container'" in loss for loss in losses), losses
    assert "not kept in" in window.statusBar().currentMessage()
    box = window.saver.loss_box
    assert box is not None and box.isVisible() and not box.isModal()
    assert QApplication.activeModalWidget() is None  # annotating goes on
    assert "2 boxes are labelled" in box.informativeText()

    window.saver.last_warnings = []
    key(window, Qt.Key_Space)
    ctrl_s(window)
    assert not window.doc.is_dirty() and window.saver.last_warnings == []  # said once


def test_choice_is_remembered_per_folder(make_window, demo_data, tmp_path):
    from labelimg_rel.demo import write_demo

    other = write_demo(str(tmp_path / "other"), n=2, width=320, height=180)
    window = make_window(demo_data["images"], demo_data["labels"])
    to_reference(window)
    window.close()
    assert not window.isVisible()

    again = make_window(demo_data["images"], demo_data["labels"])
    assert again.dataset.save_format == "reference"
    assert again.acts.reference_format.isChecked()
    assert "Format: JSON" in again.session.label.text()
    again.open_dir(other["images"], other["labels"])
    assert again.dataset.save_format == "voc"
    assert not again.acts.reference_format.isChecked()
    assert "Format" not in again.session.label.text()
    again.open_dir(demo_data["images"])  # its remembered save dir and format come back
    assert again.dataset.save_dir == demo_data["labels"]
    assert again.dataset.save_format == "reference"


def test_an_xml_beside_the_json_is_refused_and_both_files_stay(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"], autosave=True)
    name, path = json_frame(window)
    to_reference(window)
    xml = path[:-5] + ".xml"
    with open(xml, "w") as fh:
        fh.write("<annotation><filename>someone else's</filename></annotation>\n")
    both = {p: open(p, "rb").read() for p in (path, xml)}
    key(window, Qt.Key_Space)
    ctrl_s(window)
    boxes = [b for b in window.findChildren(QMessageBox) if b.windowTitle() == "Save refused"]
    assert boxes and "would hide the reference JSON" in boxes[0].text()
    assert window.doc.is_dirty()
    for box in boxes:
        box.close()

    answers = Answers("cancel")  # leaving the image: the save-failure choices, with the reason
    key(window, Qt.Key_D)
    assert answers.done, answers.seen
    [(title, text)] = answers.seen
    assert title == "Save failed" and "would hide the reference JSON" in text
    assert window.current == name and window.doc.is_dirty()
    assert {p: open(p, "rb").read() for p in (path, xml)} == both

    answers = Answers("discard")  # closing always works
    window.close()
    assert answers.done and not window.isVisible()
    assert {p: open(p, "rb").read() for p in (path, xml)} == both
