"""Images copied into the open folder join the Files list where the folder's order puts them
(natural order), read at once (status, counts), while the current image, its selected row and
the list's filter stay; D and A then step through them. Before, the status bar only said that
Ctrl+U would list them."""

from __future__ import annotations

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation

FOLLOW_MS = 3000
SIZE = (320, 240)


def _rows(window) -> list[str]:
    return window.files_panel.visible_names()


def _selected(window) -> str:
    panel = window.files_panel
    return panel.proxy.data(panel.view.currentIndex(), Qt.ItemDataRole.UserRole)


def test_images_copied_in_join_the_list_in_order(make_window, tmp_path, qtbot):
    folder = tmp_path / "live"
    for n in (1, 3, 10):
        make_image(folder / f"frame_{n}.png", SIZE)
    window = make_window(folder)
    key(window, Qt.Key_D)
    assert window.current == "frame_3.png" and _selected(window) == "frame_3.png"

    make_image(folder / "frame_2.png", SIZE)  # copied in by a camera or a colleague
    make_image(folder / "frame_20.png", SIZE)
    ann = ImageAnnotation("frame_20.png", *SIZE)
    ann.add_box("cup", (10, 10, 60, 60))
    write_voc(ann, folder / "frame_20.xml")
    qtbot.waitUntil(lambda: len(_rows(window)) == 5, timeout=FOLLOW_MS)
    assert _rows(window) == ["frame_1.png", "frame_2.png", "frame_3.png", "frame_10.png",
                             "frame_20.png"]
    assert window.current == "frame_3.png" and _selected(window) == "frame_3.png"
    assert window.files_panel.model.infos["frame_20.png"].boxes == 1
    assert window.files_panel.progress.text().startswith("1 / 5 labelled")
    assert "2 images added to the list" in window.statusBar().currentMessage()
    assert window.dataset.images == _rows(window)

    key(window, Qt.Key_A)
    assert window.current == "frame_2.png"
    for _ in range(3):
        key(window, Qt.Key_D)
    assert window.current == "frame_20.png" and len(window.doc.ann.boxes) == 1


def test_a_filtered_list_keeps_its_filter_when_images_join(make_window, tmp_path, qtbot):
    folder = tmp_path / "live"
    for name in ("cam_a_1.png", "cam_b_1.png"):
        make_image(folder / name, SIZE)
    window = make_window(folder)
    window.files_panel.filter.setText("cam_a")
    assert _rows(window) == ["cam_a_1.png"]
    make_image(folder / "cam_a_2.png", SIZE)
    make_image(folder / "cam_b_2.png", SIZE)
    qtbot.waitUntil(lambda: len(window.files_panel.model.names) == 4, timeout=FOLLOW_MS)
    assert _rows(window) == ["cam_a_1.png", "cam_a_2.png"]
    assert window.current == "cam_a_1.png"
