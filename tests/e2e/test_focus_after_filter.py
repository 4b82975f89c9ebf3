"""Focus around the Files dock: the filter's clear button gives the keys back to the canvas, so
the next D steps instead of typing "d" into the filter; digits typed in the Files list find
files there and never reach the canvas's predicate keys."""

from gui_helpers import click_box
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QToolButton

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image


def _window(make_window, tmp_path, names=("10.png", "20.png", "30.png")):
    for name in names:
        make_image(tmp_path / "img" / name, (600, 400))
        ann = ImageAnnotation(filename=name, width=600, height=400)
        for j, label in enumerate(("red container", "orange container")):
            ann.add_box(label, (40 + 180 * j, 150, 140 + 180 * j, 250))
        write_voc(ann, tmp_path / "img" / (name[:-4] + ".xml"))
    window = make_window(tmp_path / "img")
    if window.acts.inverse.isChecked():
        window.acts.inverse.trigger()
    return window


def test_filter_clear_button_gives_the_keys_back_so_d_steps(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    flt = window.files_panel.filter
    QTest.mouseClick(flt, Qt.LeftButton)
    QTest.keyClicks(flt, "0.png")
    assert QApplication.focusWidget() is flt
    clear = next(b for b in flt.findChildren(QToolButton) if b.isVisible())
    QTest.mouseClick(clear, Qt.LeftButton)
    QTest.qWait(20)
    assert flt.text() == ""
    focus = QApplication.focusWidget()
    assert focus is window.view, focus
    QTest.keyClick(focus, Qt.Key_D)
    assert flt.text() == "" and window.current == "20.png"


def test_digits_typed_in_the_files_list_do_not_make_a_relation(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 1)
    click_box(window, 2)
    assert window.scene.pair() == (1, 2)
    view = window.files_panel.view
    rect = view.visualRect(window.files_panel.proxy.index(0, 0))  # the open image's row
    QTest.mouseClick(view.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
    QTest.qWait(20)
    QTest.keyClicks(QApplication.focusWidget(), "30")  # find 30.png by typing its name
    QTest.qWait(20)
    assert window.doc.ann.relations == {}  # 3 and 0 were not predicate keys
    assert window.doc.undo_stack.count() == 0
    assert view.currentIndex().data(Qt.UserRole) == "30.png"
    QTest.keyClick(QApplication.focusWidget(), Qt.Key_Return)  # Enter opens it
    QTest.qWait(20)
    assert window.current == "30.png"
    assert QApplication.focusWidget() is window.view  # and the canvas has the keys again
