"""The Files list's filter matches the file name only: typing "3" kept "kitchen_1.jpg" for its
"3b/1r" count (and, with predictions, every "◆ 3" row), and "an" kept every "annotated" row."""

from conftest import make_image
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def labelled(folder, name: str, boxes: int) -> None:
    make_image(folder / name, (320, 240))
    ann = ImageAnnotation(filename=name, width=320, height=240)
    for i in range(boxes):
        ann.add_box("cup", (10 + 60 * i, 10, 50 + 60 * i, 60))
    if boxes > 1:
        ann.add_relation(1, "left of", 2)
    write_voc(ann, str(folder / (name[:-4] + ".xml")))


def test_file_filter_matches_names_not_counts(make_window, tmp_path, qtbot):
    folder = tmp_path / "images"
    labelled(folder, "kitchen_1.jpg", 3)
    labelled(folder, "shelf_3.jpg", 1)
    make_image(folder / "table_2.jpg", (320, 240))
    window = make_window(folder)
    files = window.files_panel
    files.model.finish_scan()
    qtbot.waitUntil(lambda: "3b/1r" in files.proxy.data(files.proxy.index(0, 0)))
    QTest.mouseClick(files.filter, Qt.LeftButton)
    QTest.keyClicks(files.filter, "3")
    assert files.visible_names() == ["shelf_3.jpg"]  # not kitchen_1 for its 3 boxes
    files.filter.clear()
    QTest.keyClicks(files.filter, "AN")
    assert files.visible_names() == []  # "annotated" is a status, not a name
    files.filter.clear()
    QTest.keyClicks(files.filter, "TAB")
    assert files.visible_names() == ["table_2.jpg"]  # any case
    assert "file name" in files.filter.placeholderText()
    assert "name" in files.filter.toolTip()
