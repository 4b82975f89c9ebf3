"""Malformed YOLO and labelme files (the fuzz corpus's families) open read-only in the window
with their one-line reason, in a VOC folder and in one saved as YOLO; Ctrl+S, W and leaving the
image write nothing, so the file and classes.txt stay as they were."""

from __future__ import annotations

import sys

import pytest
from fuzz_corpus import detector_folder, tree_digest
from gui_helpers import key
from PyQt5.QtCore import Qt

CASES = ["yolo_class_beyond_names.txt", "yolo_not_utf8.txt", "yolo_superscript_digit.txt",
         "labelme_nan_point.json", "labelme_shapes_not_list.json"]


@pytest.mark.parametrize("save_format", ["voc", "yolo"])
def test_bad_detector_files_open_read_only_and_are_never_written(
        make_window, tmp_path, monkeypatch, save_format):
    escaped: list[str] = []
    monkeypatch.setattr(sys, "excepthook",
                        lambda kind, value, tb: escaped.append(f"{kind.__name__}: {value}"))
    folder, bad = detector_folder(tmp_path)
    assert set(CASES) <= bad
    window = make_window(folder, autosave=True)
    if save_format == "yolo":
        window.yolo_format.action.trigger()
        assert window.dataset.save_format == "yolo"
    before = tree_digest(folder, (folder / ".labelimg-rel",))
    for name in CASES:
        image = name.rsplit(".", 1)[0] + ".png"
        assert window.open_image(image), name
        assert window.doc.read_only, name
        reason = window.doc.read_only_reason
        assert reason and "\n" not in reason, (name, reason)
        key(window, Qt.Key_W)  # no drawing on a refused file
        key(window, Qt.Key_S, Qt.ControlModifier)
        assert not window.doc.is_dirty()
    assert window.open_image("good_yolo.png") and not window.doc.read_only
    assert tree_digest(folder, (folder / ".labelimg-rel",)) == before
    assert not escaped, escaped
