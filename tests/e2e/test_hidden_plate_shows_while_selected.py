"""An arrow whose plate found no room shows its plate, and takes clicks on it, while the arrow
is selected (here from the relation table), and stops when it is unselected."""

from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations
from tests.conftest import make_image


def _row_of_boxes(folder) -> None:
    """Ten boxes in a row, every pair related: most plates share one strip, many are hidden."""
    make_image(folder / "ten.jpg", (1920, 1080), (150, 110, 70))
    ann = ImageAnnotation(filename="ten.jpg", width=1920, height=1080)
    for i in range(10):
        x = 40 + i * 185
        ann.add_box("red container", (x, 500, x + 150, 640))
    for s, p, o in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(s, p, o)
    write_voc(ann, str(folder / "ten.xml"))


def _hidden_with_a_free_corner(arrows):
    """An arrow with a hidden plate and a point of its plate's home that the arrow does not
    take now (off its line): the plate's own area."""
    for arrow in arrows:
        r = arrow.anchor_rect().adjusted(1, 1, -1, -1)
        for corner in (r.topLeft(), r.topRight(), r.bottomLeft(), r.bottomRight()):
            if not arrow.shape().contains(corner):
                return arrow, corner
    raise AssertionError("every hidden plate's home lies on its arrow")


def test_a_hidden_plate_shows_and_takes_clicks_while_its_arrow_is_selected(make_window,
                                                                          tmp_path):
    _row_of_boxes(tmp_path / "img")
    window = make_window(tmp_path / "img")
    scene = window.scene
    scene.ensure_layout()
    hidden = [a for a in scene.arrows.values() if a.laid_out and a.placed is None]
    assert hidden
    arrow, home = _hidden_with_a_free_corner(hidden)
    assert not arrow.label_rect().isValid()

    table = window.relations_panel.table
    row = window.relations_panel.model.ids.index(arrow.relation_id)
    table.scrollTo(window.relations_panel.model.index(row, 0))
    QTest.mouseClick(table.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier,
                     table.visualRect(window.relations_panel.model.index(row, 2)).center())
    assert scene.selected_relation_ids() == [arrow.relation_id]
    assert arrow.plate_shown() and arrow.shape().contains(home)
    assert arrow.boundingRect().contains(arrow.anchor_rect())

    scene.select_only([])  # unselected: hidden again, and no longer hit there
    assert not arrow.plate_shown() and not arrow.shape().contains(home)
