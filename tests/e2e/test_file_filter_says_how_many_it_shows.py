"""The Files list's counts line says how many rows the filter shows: typing "0002" left 4 of 12
rows under a line that still read "9 / 12 labelled, 0 verified", and nothing said why D stopped
at the fourth."""

from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.demo import write_demo


def test_file_filter_says_how_many_it_shows(make_window, tmp_path, qtbot):
    demo = write_demo(str(tmp_path / "demo"), n=12, width=320, height=180)
    window = make_window(demo["images"], demo["labels"])
    files = window.files_panel
    qtbot.waitUntil(lambda: "/ 12 labelled" in files.progress.text())
    assert "filter" not in files.progress.text()
    QTest.mouseClick(files.filter, Qt.LeftButton)
    QTest.keyClicks(files.filter, "0002")
    shown = files.proxy.rowCount()
    assert 0 < shown < 12
    qtbot.waitUntil(lambda: files.progress.text().endswith(f"filter shows {shown}"))
    assert "/ 12 labelled" in files.progress.text()  # the folder's counts stay
    QTest.keyClick(files.filter, Qt.Key_Escape)  # the keys go back to the canvas; filter kept
    files.filter.clear()  # the clear (x) button's effect
    qtbot.waitUntil(lambda: "filter" not in files.progress.text())
