"""Moving through a folder: autosave, verify, reopen, reference labels, unreadable files, status."""

import json
import os

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QMessageBox

from labelimg_rel.dataset import Status
from labelimg_rel.formats.voc import read_voc
from tests.conftest import make_image
from tests.gui_helpers import answer_next_dialog, click_box, drag, key


def test_demo_folder_opens_with_reference_and_voc_relations(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    first = window.current
    assert window.doc.source_path.endswith(".json")  # frame 0 is reference JSON
    assert len(window.doc.ann.relations) == 12 and len(window.scene.arrows) == 12
    assert window.files_panel.progress.text() == "5 / 6 labelled, 0 verified"
    key(window, Qt.Key_D)
    assert window.current != first and window.doc.source_path.endswith(".xml")
    assert len(window.scene.arrows) == 12


def test_verify_autosave_on_next_and_reopen_identical(make_window, demo_data):
    labels = demo_data["labels"]
    before = set(os.listdir(labels))
    window = make_window(demo_data["images"], labels)
    name = window.current
    original_json = open(os.path.join(labels, name.replace(".jpg", ".json"))).read()
    key(window, Qt.Key_Space)
    assert window.doc.ann.verified and "✔ verified" in window.view.overlay_lines
    assert window.isWindowModified()
    key(window, Qt.Key_D)  # autosave is on by default
    saved = os.path.join(labels, name.replace(".jpg", ".xml"))
    assert set(os.listdir(labels)) == before | {os.path.basename(saved), ".labelimg-rel"}
    ann = read_voc(saved)
    assert ann.verified and len(ann.boxes) == 4 and len(ann.relations) == 12
    # The reference file it came from is never touched.
    assert open(os.path.join(labels, name.replace(".jpg", ".json"))).read() == original_json
    assert window.files_panel.model.infos[name].status == Status.VERIFIED
    assert "1 verified" in window.files_panel.progress.text()
    key(window, Qt.Key_A)
    assert window.current == name and window.doc.source_path == saved
    assert window.doc.ann.boxes == ann.boxes and window.doc.ann.relations == ann.relations


def test_unlabelled_frame_gets_a_file_only_when_edited(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[3])  # unlabelled in the demo
    assert window.doc.ann.boxes == {}
    key(window, Qt.Key_D)
    assert not os.path.exists(window.dataset.save_path(window.dataset.images[3]))
    window.open_image(window.dataset.images[3])
    answer_next_dialog("yel")
    key(window, Qt.Key_W)
    drag(window, (20, 20), (80, 80))
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert read_voc(window.dataset.save_path(window.current)).boxes[1].label == "yellow container"


def test_autosave_off_asks_and_is_remembered(make_window, demo_data, monkeypatch):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.acts.autosave.trigger()  # off
    assert window.prefs.autosave is False
    key(window, Qt.Key_Space)
    asked = []
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: asked.append(a[2]) or QMessageBox.Cancel)
    current = window.current
    key(window, Qt.Key_D)
    assert asked and window.current == current  # cancelled: stays on the image
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.Discard)
    key(window, Qt.Key_D)
    assert window.current != current
    assert not os.path.exists(window.dataset.save_path(current))
    assert make_window().acts.autosave.isChecked() is False


def test_closing_with_unsaved_changes_asks(make_window, demo_data, monkeypatch):
    window = make_window(demo_data["images"], demo_data["labels"], autosave=False)
    key(window, Qt.Key_Space)
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.Cancel)
    window.close()
    assert window.isVisible()
    monkeypatch.setattr(QMessageBox, "question", lambda *a, **k: QMessageBox.Save)
    window.close()
    assert not window.isVisible()
    assert read_voc(window.dataset.save_path(window.current)).verified


def dismiss_dialogs(window) -> list[str]:
    """Close the open error dialogs (they are window-modal) and return their texts."""
    shown = [w for w in window.findChildren(QMessageBox) if w.isVisible()]
    for dialog in shown:
        dialog.accept()
    return [d.text() for d in shown]


def test_unreadable_annotation_is_left_byte_identical(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png")
    bad = tmp_path / "img" / "a.xml"
    bad.write_bytes(b"<annotation><object><name>cup</name>")
    window = make_window(tmp_path / "img")
    assert window.doc.read_only and "well-formed" in window.last_error
    assert "left untouched" in dismiss_dialogs(window)[0]
    assert any("read-only" in line for line in window.view.overlay_lines)
    key(window, Qt.Key_W)
    assert window.scene.drawing is False
    key(window, Qt.Key_Space)
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert "left untouched" in dismiss_dialogs(window)[0]  # the refused save says why
    assert bad.read_bytes() == b"<annotation><object><name>cup</name>"
    assert window.files_panel.model.infos["a.png"].status == Status.UNREADABLE
    window.acts.overwrite.trigger()
    key(window, Qt.Key_Space)
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert read_voc(bad).verified


def test_image_that_fails_to_decode_is_marked_and_skipped(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png")
    (folder / "b.png").write_bytes(b"\x89PNG\r\n\x1a\nbroken")
    make_image(folder / "c.png")
    window = make_window(folder)
    key(window, Qt.Key_D)
    assert window.current == "c.png"
    assert window.files_panel.model.infos["b.png"].status == Status.UNREADABLE


def test_ambiguous_reference_relations_are_flagged_on_the_canvas(make_window, tmp_path):
    folder = tmp_path / "img"
    make_image(folder / "a.png", (400, 300))
    boxes = [{"label": lab, "coordinates": {"x": x, "y": 150, "width": 40, "height": 40}}
             for lab, x in (("red container", 50), ("red container", 200),
                            ("robot manipulator", 330))]
    preds = [{"ID": "1", "subject_label": "robot manipulator", "object_label": "red container",
              "predicate": "right of"}]
    (folder / "a.json").write_text(json.dumps([{"image": "a.png", "annotations": boxes,
                                                "predicates": preds}]))
    window = make_window(folder)
    [arrow] = window.scene.arrows.values()
    assert arrow.flagged and arrow.tag.text().startswith("⚠")
    assert "ambiguous" in arrow.toolTip()
    assert window.files_panel.model.infos["a.png"].flagged == 1
    assert "⚠ 1 issue" in window.files_panel.model.data(window.files_panel.model.index(0))


def test_file_list_filter_and_navigation(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    names = window.dataset.images
    window.files_panel.filter.setText(names[3][8:13])
    assert window.files_panel.visible_names() == [names[3]]
    window.files_panel.filter.setText("")
    window.open_image(names[-1])
    key(window, Qt.Key_D)
    assert window.current == names[-1]  # stays on the last image
    key(window, Qt.Key_A)
    click_box(window, 1)
    assert window.scene.picks == [1]


def test_switching_folders_mid_scan_keeps_only_the_new_statuses(make_window, demo_data, tmp_path):
    other = tmp_path / "other"
    make_image(other / "x.png")
    window = make_window()
    window.open_dir(demo_data["images"], demo_data["labels"])  # scan starts in the background
    window.open_dir(str(other))
    window.files_panel.model.finish_scan()
    model = window.files_panel.model
    assert set(model.infos) == {"x.png"}
    assert model.counts()[Status.NONE] == 1 and sum(model.counts().values()) == 1
