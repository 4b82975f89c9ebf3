"""The status bar's session label elided every part as a path, so 'Save: beside the images'
read 'Save: ... the images' at 1366x768. Words are kept whole; only paths are elided."""

from conftest import make_image
from PyQt5.QtWidgets import QApplication


def test_the_status_bar_keeps_beside_the_images_whole(make_window, tmp_path):
    folder = tmp_path / "a_folder_with_a_long_enough_name" / "images"
    make_image(folder / "a.png", (400, 300))
    window = make_window(folder)
    window.resize(1366, 768)
    QApplication.processEvents()
    text = window.session.label.text()
    assert "Save: beside the images" in text and "Poses: none" in text
    assert "Images: …" in text or "Images: ..." in text  # the long path is still elided
