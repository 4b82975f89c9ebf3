"""Exporting a folder with one labelled frame from the menu said 'Exported 1 images, ...'.
Counts of one are singular now; larger counts keep the plural."""

from conftest import make_image
from gui_helpers import click_box, draw_box, export_from_menu, key
from PyQt5.QtCore import Qt


def test_an_export_of_one_image_says_1_image(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (400, 300))
    window = make_window(tmp_path / "img")
    draw_box(window, "red container", (40, 40), (160, 140))
    draw_box(window, "orange container", (220, 60), (360, 200))
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # and its inverse: 2 relations
    key(window, Qt.Key_S, Qt.ControlModifier)
    out = tmp_path / "vg"
    export_from_menu(window, out)
    assert window.statusBar().currentMessage() == (
        f"Exported 1 image, 2 objects, 2 relationships to {out}")
