"""Which boxes and relations are selected is one state (``window.selection``) that the canvas,
the Objects list and the Predicates table show alike, whichever of them the user clicks."""

from conftest import make_image
from gui_helpers import click, click_box
from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def _window(make_window, tmp_path):
    folder = tmp_path / "img"
    for name in ("a.png", "b.png"):
        make_image(folder / name, (640, 480))
        ann = ImageAnnotation(filename=name, width=640, height=480)
        ann.add_box("red container", (40, 40, 160, 160))
        ann.add_box("orange container", (400, 60, 520, 180))
        ann.add_relation(1, "left of", 2)
        write_voc(ann, folder / name.replace(".png", ".xml"))
    return make_window(folder)


def _objects_selected(window) -> list[int]:
    items = window.objects_panel.list
    return [items.item(r).data(Qt.UserRole) for r in range(items.count())
            if items.item(r).isSelected()]


def test_a_box_clicked_on_the_canvas_is_the_selection_every_panel_shows(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 2)
    assert window.selection.boxes == [2]
    assert window.scene.selected_box_ids() == [2]
    assert _objects_selected(window) == [2]


def test_a_box_clicked_in_the_objects_list_is_selected_on_the_canvas(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    items = window.objects_panel.list
    row = next(r for r in range(items.count()) if items.item(r).data(Qt.UserRole) == 1)
    rect = items.visualItemRect(items.item(row))
    QTest.mouseClick(items.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
    assert window.selection.boxes == [1]
    assert window.scene.selected_box_ids() == [1]


def test_a_relation_picked_in_the_predicates_table_is_selected_on_the_canvas(
        make_window, tmp_path):
    window = _window(make_window, tmp_path)
    table = window.relations_panel.table
    rect = table.visualRect(table.model().index(0, 1))
    QTest.mouseClick(table.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
    assert window.selection.relations == [1]
    assert window.scene.selected_relation_ids() == [1]
    assert window.scene.arrows[1].isSelected()


def test_a_selection_set_in_the_model_is_shown_by_canvas_and_panels(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    window.selection.set([1])
    assert window.scene.selected_box_ids() == [1]
    assert _objects_selected(window) == [1]
    window.selection.set([1, 2])
    assert sorted(window.scene.selected_box_ids()) == [1, 2]
    window.selection.set([7])  # no such box on this image: nothing stays selected
    assert window.scene.selected_box_ids() == []
    assert window.selection.boxes == []


def test_the_next_image_starts_with_nothing_selected(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 1)
    assert window.selection.boxes == [1]
    QTest.keyClick(window.view.viewport(), Qt.Key_D)
    assert window.current == "b.png"
    assert window.selection.boxes == [] and window.selection.relations == []
    assert window.scene.selected_box_ids() == []


def test_a_click_on_empty_canvas_clears_the_selection(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 1)
    click(window, 300, 400)
    assert window.selection.boxes == []
