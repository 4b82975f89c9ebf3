"""After a YOLO save that kept the relations in the history only, the canvas shows what the
``.txt`` holds (boxes), as reopening the frame does, instead of relations that are in no file
of the folder for the rest of the session. The step is at the saved state: Ctrl+Z brings the
relations back on screen (unsaved), and Edit → Restore Relations Kept by a YOLO Save is offered
at once."""

import pytest
from conftest import make_image
from gui_helpers import click_box, draw_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.history import versions


@pytest.fixture
def window(make_window, tmp_path):
    for name in ("a.png", "b.png"):
        make_image(tmp_path / "img" / name, (400, 300))
    window = make_window(tmp_path / "img")
    window.yolo_format.action.trigger()
    assert window.dataset.save_format == "yolo"
    draw_box(window, "cup", (40, 40), (160, 140))
    draw_box(window, "plate", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    assert window.doc.ann.relations
    return window


def _arrows(window) -> int:
    """Arrows on the canvas (spare items kept for reuse are not in the scene)."""
    return sum(1 for item in window.scene.arrows.values() if item.scene() is window.scene
               and item.isVisible())


def test_a_yolo_save_shows_the_boxes_the_file_holds(window, tmp_path):
    triples = sorted(r.key for r in window.doc.ann.relations.values())
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert window.doc.ann.relations == {} and _arrows(window) == 0
    assert [b.label for b in window.doc.ann.boxes.values()] == ["cup", "plate"]
    assert not window.doc.is_dirty()
    assert versions(str(tmp_path / "img" / "a.xml"))[0].relations == len(triples)
    assert window.yolo_format.restore.isEnabled()
    assert "kept in the history as a.xml" in window.statusBar().currentMessage()

    key(window, Qt.Key_Z, Qt.ControlModifier)  # the relations back on screen, unsaved
    assert sorted(r.key for r in window.doc.ann.relations.values()) == triples
    assert window.doc.is_dirty() and _arrows(window) == len(triples)


def test_the_restore_command_puts_them_back_after_a_yolo_save(window):
    triples = sorted(r.key for r in window.doc.ann.relations.values())
    key(window, Qt.Key_S, Qt.ControlModifier)
    window.yolo_format.restore.trigger()
    assert sorted(r.key for r in window.doc.ann.relations.values()) == triples
    assert window.doc.is_dirty()
