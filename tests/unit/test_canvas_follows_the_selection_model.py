"""The canvas and the selection model stay in step (gui/model_bindings.py), tested on a bare
scene and document, no window: what the scene selects is mirrored into the model, what the
model is set to is selected on the scene, ids the scene does not show are dropped."""

from PyQt5.QtWidgets import QAction

from labelimg_rel.autosave import Autosave
from labelimg_rel.gui import commands as cmd
from labelimg_rel.gui.canvas.scene import AnnotationScene
from labelimg_rel.gui.document import AnnotationDocument
from labelimg_rel.gui.model_bindings import bind_autosave, bind_scene_selection
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.selection import Selection


def _bound(qtbot):
    doc = AnnotationDocument()
    ann = ImageAnnotation(filename="a.jpg", width=200, height=100)
    ann.add_box("cup", (10, 10, 50, 50))
    ann.add_box("bowl", (120, 10, 180, 60))
    ann.add_relation(1, "left of", 2)
    scene = AnnotationScene(doc, ["cup", "bowl"])
    selection = Selection()
    bind_scene_selection(scene, selection)
    doc.load(ann, "a.jpg", None)
    return doc, scene, selection


def test_an_item_selected_on_the_scene_is_in_the_model(qtbot):
    _doc, scene, selection = _bound(qtbot)
    scene.boxes[2].setSelected(True)
    assert selection.boxes == [2] and selection.relations == []
    scene.select_only(relation_ids=[1])
    assert selection.boxes == [] and selection.relations == [1]


def test_the_model_set_by_a_panel_is_selected_on_the_scene(qtbot):
    _doc, scene, selection = _bound(qtbot)
    selection.set([1, 2])
    assert sorted(scene.selected_box_ids()) == [1, 2]
    selection.set(relations=[1])
    assert scene.selected_box_ids() == [] and scene.selected_relation_ids() == [1]


def test_an_id_the_scene_does_not_show_leaves_the_model(qtbot):
    _doc, scene, selection = _bound(qtbot)
    selection.set([2, 99])
    assert scene.selected_box_ids() == [2]
    assert selection.boxes == [2]


def test_a_deleted_box_leaves_the_model(qtbot):
    doc, scene, selection = _bound(qtbot)
    selection.set([1, 2])
    doc.push(cmd.DeleteBoxes(doc, [2]))
    assert selection.boxes == [1]


def test_another_image_leaves_nothing_selected(qtbot):
    doc, scene, selection = _bound(qtbot)
    selection.set([1])
    doc.load(ImageAnnotation(filename="b.jpg", width=200, height=100), "b.jpg", None)
    assert selection.boxes == [] and scene.selected_box_ids() == []


def test_the_autosave_toggle_shows_and_sets_the_model(qtbot):
    values: dict[str, bool] = {}

    class Store:
        def flag(self, key: str, default: bool) -> bool:
            return values.get(key, default)

        def set_flag(self, key: str, value: bool) -> None:
            values[key] = value

    autosave = Autosave(Store())
    toggle = QAction("Autosave")
    toggle.setCheckable(True)
    bind_autosave(toggle, autosave)
    assert toggle.isChecked()
    toggle.setChecked(False)  # by code: no triggered signal, the preference follows anyway
    assert values == {"autosave": False} and not autosave.on
    autosave.set(True)
    assert toggle.isChecked()
