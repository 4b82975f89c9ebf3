"""Relations: three ways to create one, arrows that follow boxes, edit, reverse, delete, undo."""

from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import answer_next_dialog, box_centre, click, click_box, drag, key


def _window_with_boxes(make_window, tmp_path, labels=("red container", "orange container",
                                                      "robot manipulator"), inverse=False):
    """Three boxes in a row. Inverse completion is off unless asked for: these tests follow
    one relation through each path (test_relation_assist.py covers the inverses)."""
    make_image(tmp_path / "img" / "a.png", (600, 400))
    ann = ImageAnnotation(filename="a.png", width=600, height=400)
    for i, label in enumerate(labels):
        ann.add_box(label, (40 + 180 * i, 150, 140 + 180 * i, 250))
    write_voc(ann, tmp_path / "img" / "a.xml")
    window = make_window(tmp_path / "img")
    if window.acts.inverse.isChecked() != inverse:
        window.acts.inverse.trigger()
    return window


def relate(window, *triples) -> None:
    """Click subject, click object, press the predicate's number key, for each triple."""
    for s, o, n in triples:
        click_box(window, s)
        click_box(window, o)
        key(window, n)


def keys_of(window):
    return sorted(r.key for r in window.doc.ann.relations.values())


def test_click_click_r_and_pick_in_the_picker(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    click_box(window, 1)
    click_box(window, 2)
    assert window.scene.pair() == (1, 2)
    seen = answer_next_dialog(keys=(Qt.Key_1,))  # number key picks 'left of'
    key(window, Qt.Key_R)
    assert seen == ["Predicate"]
    assert keys_of(window) == [(1, "left of", 2)]
    assert window.isWindowModified()  # the reference tool forgot this


def test_picker_type_ahead_and_enter(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    click_box(window, 3)
    click_box(window, 1)
    answer_next_dialog("ri")
    window.relations_panel.create_button.click()
    assert keys_of(window) == [(3, "right of", 1)]


def test_right_drag_from_subject_to_object(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    answer_next_dialog(keys=(Qt.Key_3,))
    drag(window, box_centre(window, 2), box_centre(window, 3), button=Qt.RightButton)
    assert keys_of(window) == [(2, "above", 3)]


def test_predicate_button_with_two_boxes_picked(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    click_box(window, 2)
    click_box(window, 1)
    right_of = next(b for b in window.relations_panel.predicate_buttons if "right of" in b.text())
    QTest.mouseClick(right_of, Qt.LeftButton)
    assert keys_of(window) == [(2, "right of", 1)]
    # And the number keys on the canvas do the same in one press.
    click_box(window, 1)
    click_box(window, 3)
    key(window, Qt.Key_1)
    assert keys_of(window) == [(1, "left of", 3), (2, "right of", 1)]


def test_same_label_boxes_keep_distinct_relations_through_save_and_reload(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path,
                                ("red container", "red container", "robot manipulator"))
    relate(window, (3, 1, Qt.Key_2), (3, 2, Qt.Key_1))
    assert keys_of(window) == [(3, "left of", 2), (3, "right of", 1)]
    key(window, Qt.Key_S, Qt.ControlModifier)
    back = read_voc(tmp_path / "img" / "a.xml")
    assert sorted(r.key for r in back.relations.values()) == keys_of(window)
    reopened = make_window(tmp_path / "img")  # inverse setting is remembered: still off
    assert keys_of(reopened) == keys_of(window)
    assert len(reopened.scene.arrows) == 2


def test_arrows_follow_a_moved_box_and_both_directions_show(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    relate(window, (1, 2, Qt.Key_1), (2, 1, Qt.Key_2))
    a12, a21 = (window.scene.arrows[r] for r in (1, 2))
    assert a12.line().p1() != a21.line().p2()  # side by side, not on top of each other
    before = a12.line()
    click_box(window, 2)
    drag(window, box_centre(window, 2), (box_centre(window, 2)[0], 330))
    after = a12.line()
    assert after.p2().y() > before.p2().y() + 40
    # Arrow tip sits on the object's border, not at its corner or centre.
    rect = window.scene.boxes[2].scene_rect_now()
    tip = after.p2()
    on_border = min(abs(tip.x() - rect.left()), abs(tip.x() - rect.right()),
                    abs(tip.y() - rect.top()), abs(tip.y() - rect.bottom()))
    assert on_border < 1.0


def test_deleting_a_box_removes_its_relations_and_undo_restores_both(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    relate(window, (1, 2, Qt.Key_1), (3, 2, Qt.Key_2), (1, 3, Qt.Key_1))
    click(window, 5, 5)
    click(window, 270, 160)  # inside box 2, clear of the arrow 1 -> 3 across its middle
    key(window, Qt.Key_Delete)
    assert list(window.doc.ann.boxes) == [1, 3] and keys_of(window) == [(1, "left of", 3)]
    assert len(window.scene.arrows) == 1
    key(window, Qt.Key_Z, Qt.ControlModifier)
    assert list(window.doc.ann.boxes) == [1, 2, 3]
    assert keys_of(window) == [(1, "left of", 2), (1, "left of", 3), (3, "right of", 2)]
    assert len(window.scene.arrows) == 3
    key(window, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert len(window.doc.ann.relations) == 1


def test_change_reverse_and_delete_in_the_panel_are_undoable(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    panel = window.relations_panel
    panel.table.selectRow(0)
    assert window.scene.selected_relation_ids() == [1]  # row selects the arrow
    assert window.scene.pair() == (1, 2)  # and marks both boxes
    idx = panel.model.index(0, 2)
    panel.model.setData(idx, "above")
    assert keys_of(window) == [(1, "above", 2)]
    panel.select_ids([1])
    QTest.mouseClick(next(b for b in panel.findChildren(type(panel.create_button))
                          if b.text() == "Reverse"), Qt.LeftButton)
    assert keys_of(window) == [(2, "above", 1)]
    texts = [window.doc.undo_stack.text(i) for i in range(window.doc.undo_stack.count())]
    assert texts[-2:] == ["Change relation #1 to 'above'", "Reverse relation #1"]
    window.acts.undo.trigger()
    window.acts.undo.trigger()
    assert keys_of(window) == [(1, "left of", 2)]
    panel.select_ids([1])
    window.relations_panel.delete_clicked.emit()
    assert keys_of(window) == []


def test_filter_shows_only_the_selected_box_relations(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    relate(window, (1, 2, Qt.Key_1), (3, 2, Qt.Key_2))
    panel = window.relations_panel
    panel.filter.setCurrentText("Selected box only")
    click_box(window, 3)
    assert panel.model.ids == [2]
    panel.filter.setCurrentText("None")
    assert panel.model.ids == []


def test_objects_dock_hides_a_box_and_its_arrows(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    item = window.objects_panel.list.item(1)  # box #2
    item.setCheckState(Qt.Unchecked)
    assert not window.scene.boxes[2].isVisible()
    assert not window.scene.arrows[1].isVisible()
    item.setCheckState(Qt.Checked)
    assert window.scene.boxes[2].isVisible() and window.scene.arrows[1].isVisible()


def test_a_hidden_box_stays_hidden_through_edits_until_the_image_reloads(make_window, tmp_path):
    window = _window_with_boxes(make_window, tmp_path)
    window.objects_panel.list.item(2).setCheckState(Qt.Unchecked)  # box #3
    assert not window.scene.boxes[3].isVisible()
    click_box(window, 1)
    key(window, Qt.Key_Right)  # an edit of another box rebuilds the list
    assert window.objects_panel.list.item(2).checkState() == Qt.Unchecked
    assert not window.scene.boxes[3].isVisible()
    window.visibility.set_visible(3, True)  # one state: the list follows the canvas' store
    assert window.scene.boxes[3].isVisible()
    assert window.objects_panel.list.item(2).checkState() == Qt.Checked
    window.scene.select_only([3])
    window.visibility.set_visible(3, False)
    key(window, Qt.Key_Delete)  # hiding deselected it: Delete removes nothing unseen
    assert 3 in window.doc.ann.boxes and not window.scene.boxes[3].isVisible()
    window.reload_current()  # another load of the image: every box shows again
    assert window.scene.boxes[3].isVisible() and not window.visibility.hidden()
    assert window.objects_panel.list.item(2).checkState() == Qt.Checked
