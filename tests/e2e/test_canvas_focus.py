"""Focus on one box: its outgoing and incoming arrows told apart, the rest dimmed or hidden."""

from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.panels.relations_panel import FILTER_ALL, FILTER_SELECTED
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import click, click_box, key, to_view


def _window(make_window, tmp_path):
    make_image(tmp_path / "img" / "a.png", (600, 400))
    ann = ImageAnnotation(filename="a.png", width=600, height=400)
    for i, label in enumerate(("red container", "orange container", "robot manipulator")):
        ann.add_box(label, (40 + 180 * i, 150, 140 + 180 * i, 250))
    ann.add_relation(1, "left of", 2)  # 1
    ann.add_relation(2, "right of", 1)  # 2
    ann.add_relation(2, "left of", 3)  # 3
    ann.add_relation(1, "left of", 3)  # 4
    write_voc(ann, tmp_path / "img" / "a.xml")
    return make_window(tmp_path / "img")


def _roles(window):
    return {rid: a.role for rid, a in window.scene.arrows.items()}


def test_hover_and_selection_focus_a_box(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    assert set(_roles(window).values()) == {""}
    box = window.doc.ann.boxes[3]
    QTest.mouseMove(window.view.viewport(), to_view(window, box.center[0], box.ymin + 20))
    assert _roles(window) == {1: "dim", 2: "dim", 3: "in", 4: "in"}
    click(window, 5, 5)  # away from everything: no focus once the mouse left the box
    assert set(_roles(window).values()) == {""}
    click_box(window, 2)
    assert _roles(window) == {1: "in", 2: "out", 3: "out", 4: "dim"}
    colours = {a.colour().rgba() for rid, a in window.scene.arrows.items() if rid in (2, 3)}
    assert len(colours) == 1 and window.scene.arrows[1].colour().rgba() not in colours
    assert window.scene.arrows[4].colour().alpha() < 100  # dimmed


def test_relation_table_follows_the_selected_box(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    panel = window.relations_panel
    assert panel.filter.currentText() == FILTER_ALL
    click_box(window, 3)
    assert panel.filter.currentText() == FILTER_SELECTED
    assert sorted(panel.model.ids) == [3, 4]
    click_box(window, 1)
    assert sorted(panel.model.ids) == [1, 2, 4]
    click(window, 5, 5)  # nothing selected: the user's filter comes back
    assert panel.filter.currentText() == FILTER_ALL and len(panel.model.ids) == 4


def test_f_shows_only_the_focused_box_relations(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 3)
    key(window, Qt.Key_F)
    assert window.acts.focus.isChecked()
    visible = {rid for rid, a in window.scene.arrows.items() if a.isVisible()}
    assert visible == {3, 4}
    report = window.scene.ensure_layout()
    assert set(report.plate_rects) == {3, 4}
    click_box(window, 1)  # focus moves: its relations show instead
    assert {rid for rid, a in window.scene.arrows.items() if a.isVisible()} == {1, 2, 4}
    key(window, Qt.Key_F)
    assert all(a.isVisible() for a in window.scene.arrows.values())
