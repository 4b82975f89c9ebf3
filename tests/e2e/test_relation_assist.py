"""Fewer clicks, fewer mislabels: suggestions, inverse completion, the issues dock and N."""

from PyQt5.QtCore import Qt
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import read_voc
from labelimg_rel.gui.canvas.canvas_flow import screen_rect_of
from tests.gui_helpers import answer_next_dialog, click, click_box, key, to_view


def boxes_only_frame(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[2])  # demo frame 2 has boxes and no relations
    assert len(window.doc.ann.boxes) == 4 and not window.doc.ann.relations
    return window


def test_g_enter_d_relates_a_frame_in_three_actions(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    name = window.current
    key(window, Qt.Key_G)
    assert len(window.suggestions) == 12 and len(window.scene.pending_items) == 12
    assert all(item.pending for item in window.scene.pending_items.values())
    key(window, Qt.Key_Return)
    assert len(window.doc.ann.relations) == 12 and not window.suggestions
    assert not window.scene.pending_items
    key(window, Qt.Key_D)  # autosave on the way to the next image
    saved = read_voc(window.dataset.save_path(name))
    assert len(saved.relations) == 12
    truth = read_voc(f"{demo_data['truth']}/{name[:-4]}.xml")
    agree = {r.key for r in saved.relations.values()} & {r.key for r in truth.relations.values()}
    assert len(agree) >= 6  # the container-container relations follow the boxes exactly


def test_accept_all_is_one_undo_step_and_esc_discards(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    key(window, Qt.Key_G)
    key(window, Qt.Key_Return)
    window.acts.undo.trigger()
    assert window.doc.ann.relations == {}
    key(window, Qt.Key_G)
    assert window.suggestions
    arrows_before = len(window.scene.all_arrows())
    key(window, Qt.Key_Escape)
    assert not window.suggestions
    assert len(window.scene.all_arrows()) < arrows_before  # the dashed arrows left the canvas
    assert window.doc.ann.relations == {}


def _pending_point(window, pair):
    """Where the user clicks: on the suggestion's own "predicate ?" label."""
    return window.scene.pending_items[pair].tag.scenePos()


def test_click_accepts_one_and_shift_click_changes_it(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    key(window, Qt.Key_G)
    pair = (1, 2)
    predicate = window.suggestions.predicate(*pair)
    p = _pending_point(window, pair)
    click(window, p.x(), p.y())
    assert [r.key for r in window.doc.ann.relations.values()] == [(1, predicate, 2)]
    assert pair not in window.suggestions and len(window.suggestions) == 11
    assert pair not in window.scene.pending_items
    other = (2, 1)
    p = _pending_point(window, other)
    answer_next_dialog(keys=(Qt.Key_3,))  # change the suggestion to 'above'
    QTest.mouseClick(window.view.viewport(), Qt.LeftButton, Qt.ShiftModifier,
                     to_view(window, p.x(), p.y()))
    assert window.doc.ann.find_relation(2, "above", 1) is not None
    assert window.doc.undo_stack.count() == 2  # one step per accept


def test_inverse_completion_creates_both_in_one_step(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    assert window.acts.inverse.isChecked()  # on by default
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    keys = sorted(r.key for r in window.doc.ann.relations.values())
    assert keys == [(1, "left of", 2), (2, "right of", 1)]
    window.acts.undo.trigger()
    assert window.doc.ann.relations == {}


def test_changing_or_deleting_offers_the_same_for_the_inverse(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    asked = []
    window.editor.confirm = lambda question: asked.append(question) or True
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    window.editor.set_predicate(1, "above")
    assert sorted(r.key for r in window.doc.ann.relations.values()) == \
        [(1, "above", 2), (2, "below", 1)]
    assert "inverse relation #2" in asked[0]
    window.relations_panel.select_ids([1])
    window.relations_panel.delete_clicked.emit()
    assert window.doc.ann.relations == {} and len(asked) == 2
    window.editor.confirm = lambda question: False
    click_box(window, 3)
    click_box(window, 4)
    key(window, Qt.Key_2)
    first, second = window.doc.ann.relations
    window.editor.delete_relations([first])
    assert list(window.doc.ann.relations) == [second]  # declined: the inverse stays


def test_issues_dock_and_next_image_with_issues(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.issues_panel.issues == []  # frame 0 is clean
    key(window, Qt.Key_N)
    assert window.current == window.dataset.images[1]  # the deliberately mislabelled frame
    kinds = [i.kind for i in window.issues_panel.issues]
    assert "inverse_conflict" in kinds
    window.issues_panel.list.setCurrentRow(kinds.index("inverse_conflict"))
    selected = window.scene.selected_relation_ids()
    assert len(selected) == 2
    # Fix it: reverse-engineer the wrong one from the issue and set it right.
    wrong = window.issues_panel.issues[kinds.index("inverse_conflict")].relation_ids[0]
    rel = window.doc.ann.relations[wrong]
    window.editor.confirm = lambda question: False
    window.editor.set_predicate(wrong, window.labels.inverses[rel.predicate])
    assert window.issues_panel.issues == []
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert window.files_panel.model.infos[window.current].issues == 0


def test_manual_labelling_of_a_frame_takes_18_actions_with_inverse_completion(make_window,
                                                                              demo_data):
    """Click subject, click object, press the predicate's number: 3 actions for each of the 6
    unordered pairs; inverse completion supplies the other 6 relations."""
    window = boxes_only_frame(make_window, demo_data)
    truth = read_voc(f"{demo_data['truth']}/{window.current[:-4]}.xml")
    predicates = window.labels.predicates
    actions = 0
    ids = list(truth.boxes)
    for i, a in enumerate(ids):
        for b in ids[i + 1:]:
            rel = next(r for r in truth.relations.values() if (r.subject_id, r.object_id) == (a, b))
            click_box(window, a)
            click_box(window, b)
            key(window, Qt.Key_1 + predicates.index(rel.predicate))
            actions += 3
    assert actions == 18
    assert {r.key for r in window.doc.ann.relations.values()} == \
        {r.key for r in truth.relations.values()}


def test_the_inverse_question_leaves_the_pair_in_sight(make_window, demo_data):
    window = boxes_only_frame(make_window, demo_data)
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # #1 left of, #2 its inverse
    pair = window.scene.boxes[1].scene_rect_now().united(window.scene.boxes[2].scene_rect_now())
    window.view.zoom_by(2.5)
    window.view.centerOn(pair.center())  # the pair fills the middle of the window
    for change, answer in ((lambda: window.editor.set_predicate(1, "right of"), Qt.Key_Return),
                           (lambda: window.editor.delete_relations([1]), Qt.Key_Escape)):
        shown = answer_next_dialog(keys=(answer,), geometry=True)  # Yes, then No
        change()
        [(title, where)] = shown
        assert title == "Inverse relation"
        assert not where.intersects(screen_rect_of(window.scene, window.view, [1, 2]))
    assert [r.key for r in window.doc.ann.relations.values()] == [(2, "left of", 1)]
