"""The export dialog never writes into an input or over someone's files: it checks the output
folder first, says why it refuses one, and asks before replacing a previous export."""

import os

import pytest
from PyQt5.QtCore import QTimer
from PyQt5.QtWidgets import QApplication, QMessageBox

from labelimg_rel.export import ExportOptions
from labelimg_rel.gui.export_dialog import ExportDialog
from tests.e2e.test_close_when_save_fails import snapshot
from tests.gui_helpers import Answers


def drive_export_dialog(window, steps) -> dict:
    """Trigger File → Export; in the dialog, for each (folder, answers) type the folder, press
    OK and answer what it asks; then Cancel if the dialog is still open."""
    log: dict = {"seen": [], "open_after": []}

    def fill() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, ExportDialog):
            QTimer.singleShot(10, fill)
            return
        for folder, answers in steps:
            dlg.out.setText(str(folder))
            replies = Answers(*answers)
            dlg.accept()
            log["seen"] += replies.seen
            log["open_after"].append(dlg.isVisible())
            if not dlg.isVisible():
                return
        dlg.reject()

    QTimer.singleShot(0, fill)
    window.acts.export.trigger()
    return log


@pytest.fixture
def window(make_window, demo_data):
    return make_window(demo_data["images"], demo_data["labels"])


def test_a_folder_holding_other_files_is_refused_and_left_byte_identical(window, tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    (results / "results.txt").write_bytes(b"mAP 0.41\nrecall@50 0.63\n")
    before = snapshot(results)
    log = drive_export_dialog(window, [(results, [QMessageBox.Ok])])
    [(title, text)] = log["seen"]
    assert title == "Cannot export there"
    assert text.splitlines()[0] == "The output folder is not empty and holds no previous export."
    assert log["open_after"] == [True]  # the user may pick another folder
    assert snapshot(results) == before
    assert not [n for n in os.listdir(tmp_path) if n.startswith(".results")]
    assert window.last_export is None  # no export ran


@pytest.mark.parametrize("where", ["image_dir", "save_dir", "inside_save_dir", "holds_poses"])
def test_inputs_are_refused(window, demo_data, tmp_path, where):
    window.load_poses(demo_data["poses"])
    out = {"image_dir": demo_data["images"], "save_dir": demo_data["labels"],
           "inside_save_dir": os.path.join(demo_data["labels"], "vg"),
           "holds_poses": os.path.dirname(demo_data["poses"])}[where]
    before = snapshot(os.path.dirname(demo_data["images"]))
    log = drive_export_dialog(window, [(out, [QMessageBox.Ok])])
    [(title, text)] = log["seen"]
    assert title == "Cannot export there" and "the input" in text.splitlines()[0]
    assert snapshot(os.path.dirname(demo_data["images"])) == before


def test_after_a_refusal_another_folder_exports(window, tmp_path):
    results = tmp_path / "results"
    results.mkdir()
    (results / "results.txt").write_bytes(b"keep me")
    out = tmp_path / "vg"
    log = drive_export_dialog(window, [(results, [QMessageBox.Ok]), (out, [])])
    assert log["open_after"] == [True, False]
    assert (out / "image_data.json").exists() and window.last_export.out_dir == str(out)
    assert (results / "results.txt").read_bytes() == b"keep me"
    assert window.prefs.folder(window.dataset.image_dir).export_dir == str(out)


def test_replacing_a_previous_export_is_asked(window, tmp_path):
    out = tmp_path / "vg"
    drive_export_dialog(window, [(out, [])])
    first = (out / "image_data.json").read_bytes()
    (out / "image_data.json").write_bytes(b"[]")  # so a replacement is visible
    log = drive_export_dialog(window, [(out, [QMessageBox.No])])
    [(title, text)] = log["seen"]
    assert text.startswith(f"Replace the previous export in {out}?")
    assert log["open_after"] == [True] and (out / "image_data.json").read_bytes() == b"[]"
    log = drive_export_dialog(window, [(out, [QMessageBox.Yes])])
    assert log["open_after"] == [False]
    assert (out / "image_data.json").read_bytes() == first


def test_export_to_refuses_too(window, tmp_path):
    """export_to (used by tools and tests) goes through export_vg's own check."""
    results = tmp_path / "results"
    results.mkdir()
    (results / "results.txt").write_bytes(b"keep me")
    window.export_to(str(results), ExportOptions())
    assert "not empty" in window.last_error
    assert os.listdir(results) == ["results.txt"]
    assert (results / "results.txt").read_bytes() == b"keep me"
    for box in [w for w in window.findChildren(QMessageBox) if w.isVisible()]:
        box.accept()
