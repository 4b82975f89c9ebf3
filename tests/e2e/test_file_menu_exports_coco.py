"""The window had no COCO export: a user had to leave for ``labelimg-rel export coco``.
File → Export COCO JSON… writes the folder's boxes and relationships to one COCO file (after
saving the open image's edits), and says what it wrote; a folder as the target is refused
and nothing is written."""

import json
from pathlib import Path

from conftest import make_image
from gui_helpers import Answers, click_box, draw_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.gui.shortcuts_help import plain


def test_file_menu_exports_coco(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    window = make_window(tmp_path / "img", autosave=True)
    draw_box(window, "red container", (40, 40), (160, 140))
    draw_box(window, "orange container", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    file_menu = [plain(a.text()) for a in window.acts.menu("file").actions()]
    assert file_menu.index("Export COCO JSON") == file_menu.index("Export Visual Genome") + 1
    out = tmp_path / "out" / "coco.json"
    out.parent.mkdir()
    answers = Answers(Path(out))
    window.export_coco.trigger()
    assert answers.done and answers.seen == [("Export COCO JSON", str(out))]
    assert (tmp_path / "img" / "a.xml").exists()  # the edits were saved first
    doc = json.loads(out.read_text())
    assert [c["name"] for c in doc["categories"]][:2] == ["red container", "orange container"]
    assert len(doc["annotations"]) == 2 and len(doc["relationships"]) == 2
    assert window.statusBar().currentMessage() == (
        f"Exported 1 image, 2 objects, 2 relationships to {out} (COCO)")


def test_a_folder_as_the_coco_target_is_refused(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    errors = []
    window.status.error = lambda title, text: errors.append((title, text))
    assert not window.exporter.export_coco_to(str(tmp_path))
    assert errors and "is a folder, expected a .json file" in errors[0][1]
