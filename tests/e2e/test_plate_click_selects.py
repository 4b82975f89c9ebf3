"""A click on a predicate plate selects that plate's relation, whatever runs underneath it."""

from conftest import make_image
from gui_helpers import click, click_box
from PyQt5.QtCore import QPointF, Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def _crossing(make_window, tmp_path):
    """C above D (relation 1) with its plate right on the long arrow A -> B (relation 2, made
    later, so it is stacked on top of relation 1)."""
    make_image(tmp_path / "img" / "a.png", (800, 700))
    ann = ImageAnnotation(filename="a.png", width=800, height=700)
    ann.add_box("red container", (40, 200, 120, 280))  # A
    ann.add_box("orange container", (680, 200, 760, 280))  # B
    ann.add_box("yellow container", (360, 40, 440, 100))  # C
    ann.add_box("robot manipulator", (360, 567, 440, 640))  # D
    ann.add_relation(3, "above", 4)
    ann.add_relation(1, "left of", 2)
    write_voc(ann, tmp_path / "img" / "a.xml")
    return make_window(tmp_path / "img")


def _on_both(window) -> QPointF:
    """A point inside relation 1's plate that also lies on relation 2's arrow."""
    plate = window.scene.ensure_layout().plate_rects[1]
    line = window.scene.arrows[2].line()
    x = plate.center().x()
    t = (x - line.x1()) / (line.x2() - line.x1())
    p = QPointF(x, line.y1() + t * (line.y2() - line.y1()))
    assert plate.contains(p), "set-up: relation 1's plate must sit on relation 2's arrow"
    assert window.scene.arrows[2].shape().contains(p)
    return p


def test_a_click_on_a_plate_selects_its_relation_not_the_arrow_underneath(make_window, tmp_path):
    window = _crossing(make_window, tmp_path)
    p = _on_both(window)
    click(window, p.x(), p.y())
    assert window.scene.selected_relation_ids() == [1]
    assert window.relations_panel.model.ids and window.scene.arrows[1].isSelected()
    click(window, 5, 695)  # empty canvas: nothing selected
    assert window.scene.selected_relation_ids() == []
    click_box(window, 1)  # from a selected box too, the plate wins
    p = _on_both(window)
    click(window, p.x(), p.y())
    assert window.scene.selected_relation_ids() == [1]
    assert window.scene.selected_box_ids() == []


def test_ctrl_click_on_plates_adds_and_removes_their_relations(make_window, tmp_path):
    window = _crossing(make_window, tmp_path)
    p = _on_both(window)
    other = window.scene.ensure_layout().plate_rects[2].center()
    click(window, other.x(), other.y())
    assert window.scene.selected_relation_ids() == [2]
    click(window, p.x(), p.y(), modifiers=Qt.ControlModifier)
    assert sorted(window.scene.selected_relation_ids()) == [1, 2]
    click(window, p.x(), p.y(), modifiers=Qt.ControlModifier)
    assert window.scene.selected_relation_ids() == [2]
