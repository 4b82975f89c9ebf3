"""A click on a predicate plate selects that plate's relation, whatever runs underneath it."""

from conftest import make_image
from gui_helpers import click, click_box, to_view
from PyQt5.QtCore import QPointF, Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.arrows import RelationItem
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


def test_a_plate_shown_on_hover_stays_while_the_mouse_moves_onto_it_and_a_click_selects_it(
        make_window, tmp_path):
    from snapshot_scenes import SCENES, Scenes

    window = SCENES["dense_10_boxes"](Scenes(make_window, tmp_path))  # 90 arrows, some hidden
    scene, vp = window.scene, window.view.viewport()
    scene.ensure_layout()
    hidden = [a for a in scene.arrows.values() if a.laid_out and a.placed is None]
    tried = 0
    for arrow in hidden:
        line = arrow.line()
        on_line = [line.pointAt(t) for t in (0.2, 0.3, 0.45, 0.55, 0.7, 0.8)]
        spot = next((p for p in on_line if _top_arrow(scene, p) is arrow), None)
        if spot is None:
            continue  # no point of it is clear of other arrows
        QTest.mouseMove(vp, to_view(window, spot.x(), spot.y()))
        if not arrow.hovered:
            continue  # the pixel it rounds to is another arrow's
        plate = arrow.anchor_rect().center()  # where its plate shows now
        QTest.mouseMove(vp, to_view(window, plate.x(), plate.y()))
        assert arrow.hovered, f"the plate of #{arrow.relation_id} vanished under the mouse"
        click(window, plate.x(), plate.y())
        assert scene.selected_relation_ids() == [arrow.relation_id]
        click(window, 5, 535)
        tried += 1
    assert tried >= 10


def _top_arrow(scene, p):
    arrows = [i for i in scene.items(p) if isinstance(i, RelationItem)]
    return arrows[0] if arrows else None
