"""After G, every suggestion reads at full strength until the user selects a box."""

from conftest import make_image
from gui_helpers import click_box, draw_box, key
from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.arrows import DIM_ALPHA
from labelimg_rel.model import ImageAnnotation


def test_after_g_nothing_is_dimmed_until_the_user_selects_a_box(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (640, 480))
    ann = ImageAnnotation(filename="a.png", width=640, height=480)
    for i, label in enumerate(("red container", "orange container", "yellow container")):
        ann.add_box(label, (40 + 200 * i, 300, 140 + 200 * i, 400))
    write_voc(ann, tmp_path / "img" / "a.xml")
    window = make_window(tmp_path / "img")
    draw_box(window, "robot manipulator", (250, 40), (390, 160))  # the mouse rests on it
    assert window.scene.selected_box_ids() == [4]  # the last drawn box stays selected
    key(window, Qt.Key_G)
    pending = window.scene.pending_items
    assert len(pending) == 12
    assert {a.role for a in pending.values()} == {""}
    assert all(a.colour().alpha() > DIM_ALPHA for a in pending.values())
    assert window.scene.focus_box is None
    click_box(window, 1)  # the user selects: its suggestions stand out, the rest dim
    assert window.scene.focus_box == 1
    roles = {pair: a.role for pair, a in pending.items()}
    assert {roles[p] for p in roles if 1 not in p} == {"dim"}
    assert {roles[p] for p in roles if 1 in p} == {"out", "in"}
