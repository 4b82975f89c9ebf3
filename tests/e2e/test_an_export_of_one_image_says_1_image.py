"""Exporting a folder with one labelled frame from the menu said 'Exported 1 images, ...'.
Counts of one are singular now; larger counts keep the plural."""

from gui_helpers import export_from_menu, key, two_boxes_picked
from PyQt5.QtCore import Qt


def test_an_export_of_one_image_says_1_image(make_window, tmp_path):
    window = two_boxes_picked(make_window, tmp_path / "img")
    key(window, Qt.Key_1)  # and its inverse: 2 relations
    key(window, Qt.Key_S, Qt.ControlModifier)
    out = tmp_path / "vg"
    export_from_menu(window, out)
    assert window.statusBar().currentMessage() == (
        f"Exported 1 image, 2 objects, 2 relationships to {out}")
