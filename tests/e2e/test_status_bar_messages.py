"""The status bar says what a key did when it did nothing visible: D with a filter showing one
file, and N wrapping from the last image to the first."""

from gui_helpers import key
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.demo import MISLABELLED_FRAME


def test_d_with_a_filter_showing_one_file_says_so(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    flt = window.files_panel.filter
    QTest.mouseClick(flt, Qt.LeftButton)
    QTest.keyClicks(flt, images[3])
    QTest.keyClick(flt, Qt.Key_Return)
    assert window.files_panel.visible_names() == [images[3]]
    window.open_image(images[3])
    key(window, Qt.Key_D)
    assert window.current == images[3]
    message = window.statusBar().currentMessage()
    assert "filter" in message and "1 of 6" in message, message
    key(window, Qt.Key_A)
    assert "filter" in window.statusBar().currentMessage()


def test_d_on_the_last_image_says_it_is_the_last(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    window.open_image(images[-1])
    key(window, Qt.Key_D)
    assert window.current == images[-1]
    assert "last image" in window.statusBar().currentMessage().lower()


def test_n_wrapping_from_the_last_image_to_the_first_says_so(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    window.open_image(images[-1])
    key(window, Qt.Key_N)
    assert window.current == images[MISLABELLED_FRAME]
    message = window.statusBar().currentMessage()
    assert "wrapped" in message.lower() and "first" in message.lower(), message
    key(window, Qt.Key_N)  # the only one with issues: nothing to wrap to, as before
    assert window.current == images[MISLABELLED_FRAME]
