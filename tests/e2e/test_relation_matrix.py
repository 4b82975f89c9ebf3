"""The relation matrix dock, driven by keys on its table only: review, fix, create, delete, undo.

The panel is docked on a real window here with the wiring main_window.py is to get, so window
shortcuts (Delete, D, Ctrl+Z) compete with the table's keys exactly as they will in the app.
"""

from PyQt5.QtCore import Qt

from labelimg_rel.demo import MISLABELLED_FRAME
from labelimg_rel.formats.voc import read_voc
from labelimg_rel.gui.panels.matrix_panel import ISSUE_BG, PENDING_BG, RelationMatrixPanel
from tests.gui_helpers import answer_next_dialog, key

BOXES_ONLY_FRAME, CORRECT_FRAME = 2, 5  # demo frames: boxes without relations; all 12 right


def dock_matrix(window) -> RelationMatrixPanel:
    """The window's own matrix dock, shown (Ctrl+M raises it the same way)."""
    window.acts.matrix.trigger()
    return window.matrix_panel


def mkey(window, panel, k, modifiers=Qt.NoModifier) -> None:
    """A key on the matrix table (window shortcuts see it too, as for a real key press)."""
    key(window, k, modifiers, widget=panel.view)


def current(panel) -> tuple[int, int]:
    return panel.current_pair()


def go_to(window, panel, pair) -> None:
    """Arrow keys only, one cell per press (the diagonal is passable, never selected)."""
    target = panel.model.index_of(*pair)
    here = panel.view.currentIndex()
    dr, dc = target.row() - here.row(), target.column() - here.column()
    for _ in range(abs(dr)):
        mkey(window, panel, Qt.Key_Down if dr > 0 else Qt.Key_Up)
    for _ in range(abs(dc)):
        mkey(window, panel, Qt.Key_Right if dc > 0 else Qt.Key_Left)
    assert current(panel) == pair


def cell(panel, s, o, role=Qt.DisplayRole):
    return panel.model.index_of(s, o).data(role)


def walk(window, panel) -> dict:
    """Read every cell the way a reviewer does: a snake over the grid with the arrow keys."""
    ids = panel.model.ids
    go_to(window, panel, (ids[0], ids[0]))
    seen = {}
    for r in range(len(ids)):
        for step in range(len(ids)):
            index = panel.view.currentIndex()
            seen[current(panel)] = (index.data(), index.data(Qt.BackgroundRole) == ISSUE_BG)
            if step < len(ids) - 1:
                mkey(window, panel, Qt.Key_Right if r % 2 == 0 else Qt.Key_Left)
        if r < len(ids) - 1:
            mkey(window, panel, Qt.Key_Down)
    return seen


def truth_of(window, demo_data) -> dict:
    truth = read_voc(f"{demo_data['truth']}/{window.current[:-4]}.xml")
    return {(r.subject_id, r.object_id): r.predicate for r in truth.relations.values()}


def assert_agree(window, panel) -> None:
    """Document, canvas arrows, relation table and matrix cells say the same."""
    ann = window.doc.ann
    table = window.relations_panel.model
    assert sorted(window.scene.arrows) == sorted(ann.relations) == sorted(table.ids)
    issue_ids = panel.model.issue_relations()
    for rid, rel in ann.relations.items():
        assert window.scene.arrows[rid].tag.text() == rel.predicate
        assert table.index(table.ids.index(rid), 2).data() == rel.predicate
        assert rel.predicate in cell(panel, rel.subject_id, rel.object_id).split("\n")
        assert window.scene.arrows[rid].in_issue == (rid in issue_ids)
    filled = sum(len(panel.model.relation_ids(panel.model.index_of(s, o)))
                 for s in panel.model.ids for o in panel.model.ids)
    assert filled == len(ann.relations)


def test_review_and_fix_the_planted_wrong_relation_with_keys_only(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    panel = dock_matrix(window)
    for _ in range(MISLABELLED_FRAME):
        mkey(window, panel, Qt.Key_D)  # next image, without leaving the matrix
    assert window.current == window.dataset.images[MISLABELLED_FRAME]
    truth = truth_of(window, demo_data)
    seen = walk(window, panel)
    assert len(seen) == 16
    wrong = [p for p, (text, _) in seen.items() if p[0] != p[1] and text != truth[p]]
    flagged = {p for p, (_, coloured) in seen.items() if coloured}
    assert len(wrong) == 1 and wrong[0] in flagged  # the review colour points at it
    wrong = wrong[0]
    (rid,) = panel.model.relation_ids(panel.model.index_of(*wrong))
    go_to(window, panel, wrong)
    assert window.scene.selected_relation_ids() == [rid]  # the cell selects the arrow
    assert window.relations_panel.selected_ids() == [rid]  # and the table row
    before = window.doc.undo_stack.count()
    mkey(window, panel, Qt.Key_1 + window.labels.predicates.index(truth[wrong]))
    assert window.doc.undo_stack.count() == before + 1
    assert window.doc.ann.relations[rid].key == (wrong[0], truth[wrong], wrong[1])
    assert cell(panel, *wrong) == truth[wrong]
    assert cell(panel, *wrong, Qt.BackgroundRole) != ISSUE_BG
    assert window.issues_panel.issues == [] and not panel.model.issue_relations()
    assert current(panel) == wrong  # an edit keeps the cell: review carries on from here
    assert window.scene.selected_relation_ids() == [rid]
    assert window.relations_panel.selected_ids() == [rid]
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier)  # the window's undo, from the matrix
    assert cell(panel, *wrong) == seen[wrong][0] != truth[wrong]
    assert cell(panel, *wrong, Qt.BackgroundRole) == ISSUE_BG
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier | Qt.ShiftModifier)
    assert cell(panel, *wrong) == truth[wrong]
    assert_agree(window, panel)


def test_create_with_inverse_completion_fills_the_mirror_cell_and_undoes_as_one(make_window,
                                                                               demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    panel = dock_matrix(window)
    assert window.acts.inverse.isChecked()
    for _ in range(BOXES_ONLY_FRAME):
        mkey(window, panel, Qt.Key_D)
    assert window.doc.ann.relations == {} and len(panel.model.ids) == 4
    go_to(window, panel, (3, 4))
    mkey(window, panel, Qt.Key_3)  # 'above'
    keys = sorted(r.key for r in window.doc.ann.relations.values())
    assert keys == [(3, "above", 4), (4, "below", 3)]
    assert cell(panel, 3, 4) == "above" and cell(panel, 4, 3) == "below"
    assert window.doc.undo_stack.count() == 1
    assert window.scene.selected_relation_ids() == [window.doc.ann.find_relation(3, "above",
                                                                                  4).id]
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier)
    assert window.doc.ann.relations == {}
    assert cell(panel, 3, 4) == "" and cell(panel, 4, 3) == ""
    assert_agree(window, panel)
    # The diagonal takes no relation, and a number past the predicates does nothing.
    go_to(window, panel, (4, 4))
    mkey(window, panel, Qt.Key_1)
    go_to(window, panel, (4, 1))
    mkey(window, panel, Qt.Key_9)
    assert window.doc.ann.relations == {} and window.doc.undo_stack.count() == 1  # the undone


def test_delete_removes_the_cell_and_offers_the_inverse_undo_restores(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    panel = dock_matrix(window)
    window.open_image(window.dataset.images[CORRECT_FRAME])
    n = len(window.doc.ann.relations)
    go_to(window, panel, (3, 4))
    text, mirror = cell(panel, 3, 4), cell(panel, 4, 3)
    assert text and mirror
    shortcut = []  # the window's Delete (canvas selection) must leave the key to the matrix
    window.acts.delete.triggered.connect(lambda: shortcut.append(True))
    seen = answer_next_dialog(keys=(Qt.Key_Escape,))  # "Also delete the inverse?" No
    mkey(window, panel, Qt.Key_Delete)
    assert seen == ["Inverse relation"]
    assert cell(panel, 3, 4) == "" and cell(panel, 4, 3) == mirror
    assert len(window.doc.ann.relations) == n - 1
    assert window.doc.undo_stack.count() == 1 and not shortcut
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier)
    assert cell(panel, 3, 4) == text and len(window.doc.ann.relations) == n
    answer_next_dialog(keys=(Qt.Key_Return,))  # Yes: the inverse goes too, in one step
    mkey(window, panel, Qt.Key_Backspace)
    assert cell(panel, 3, 4) == "" and cell(panel, 4, 3) == ""
    assert len(window.doc.ann.relations) == n - 2 and not shortcut
    assert window.scene.selected_relation_ids() == []
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier)
    assert cell(panel, 3, 4) == text and cell(panel, 4, 3) == mirror
    assert len(window.doc.ann.relations) == n
    assert_agree(window, panel)


def test_all_12_relations_of_a_frame_read_from_the_matrix(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    panel = dock_matrix(window)
    truth = truth_of(window, demo_data)
    model = panel.model
    ids = model.ids
    assert model.rowCount() == model.columnCount() == 4
    off_diagonal = {(s, o): cell(panel, s, o) for s in ids for o in ids if s != o}
    assert off_diagonal == truth and len(truth) == 12
    assert all(not model.flags(model.index_of(b, b)) & Qt.ItemIsSelectable for b in ids)
    assert model.headerData(0, Qt.Vertical) == "red #1"
    assert model.headerData(3, Qt.Horizontal) == "robot\n#4"
    s, o = 1, 2
    assert cell(panel, s, o, Qt.ToolTipRole) == \
        f"red container #1 → {truth[(s, o)]} → orange container #2"
    assert not model.issue_relations()
    assert all(cell(panel, s, o, Qt.BackgroundRole) is None for s, o in truth)


def test_matrix_follows_the_canvas_and_table_selection(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    panel = dock_matrix(window)
    rel = window.doc.ann.find_relation(4, cell(panel, 4, 2), 2)
    window.relations_panel.select_ids([rel.id])  # a table row, as a click would
    assert current(panel) == (4, 2)
    window.scene.select_only(relation_ids=[window.doc.ann.find_relation(
        2, cell(panel, 2, 3), 3).id])  # an arrow on the canvas
    assert current(panel) == (2, 3)
    # Moving onto a cell marks its boxes as subject and object on the canvas.
    panel.pair_selected.connect(lambda s, o: window.scene.set_picks([s, o]))
    mkey(window, panel, Qt.Key_Down)
    assert current(panel) == (3, 3)  # the diagonal: passable, selects nothing
    assert window.scene.selected_relation_ids() == []
    mkey(window, panel, Qt.Key_Right)
    assert window.scene.pair() == (3, 4)
    assert window.scene.selected_relation_ids() == panel.model.relation_ids(
        panel.model.index_of(3, 4))
    # The matrix only takes focus when used: canvas keys still reach the canvas.
    key(window, Qt.Key_G)
    assert window.view.hasFocus() and not panel.view.hasFocus()


def test_pending_suggestions_are_coloured_and_a_number_accepts_one(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[BOXES_ONLY_FRAME])
    panel = dock_matrix(window)
    key(window, Qt.Key_G)
    predicate = window.suggestions.predicate(1, 2)
    assert cell(panel, 1, 2) == f"{predicate} ?"
    assert cell(panel, 1, 2, Qt.BackgroundRole) == PENDING_BG
    go_to(window, panel, (1, 2))
    mkey(window, panel, Qt.Key_1 + window.labels.predicates.index(predicate))
    assert cell(panel, 1, 2) == predicate
    assert cell(panel, 1, 2, Qt.BackgroundRole) is None
    assert (1, 2) not in window.scene.pending_items  # the canvas dropped the same suggestion
    name = window.current
    mkey(window, panel, Qt.Key_A)  # away and back (autosaved): the suggestions are gone, as on
    mkey(window, panel, Qt.Key_D)  # the canvas, though the same box ids are back
    assert window.current == name and not window.suggestions
    assert len(window.doc.ann.relations) == 2  # the accepted one and its inverse
    assert all(cell(panel, s, o, Qt.BackgroundRole) != PENDING_BG
               for s in panel.model.ids for o in panel.model.ids)


def test_stacked_predicates_and_box_edits_keep_the_matrix_in_step(make_window, demo_data):
    from labelimg_rel.gui.commands import DeleteBoxes, RelabelBox

    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    panel = dock_matrix(window)
    first = cell(panel, 1, 2)
    window.acts.inverse.trigger()  # off: one extra relation on the pair, nothing else
    window.editor.create_relation(1, 2, "above")
    assert cell(panel, 1, 2) == f"{first}\nabove"  # stacked, in id order
    go_to(window, panel, (1, 2))
    steps = window.doc.undo_stack.count()
    mkey(window, panel, Qt.Key_3)  # 'above' is already there: nothing to do
    assert window.doc.undo_stack.count() == steps
    mirror = cell(panel, 2, 1)
    mkey(window, panel, Qt.Key_4)  # several: the first (lowest id) changes
    assert cell(panel, 1, 2) == "below\nabove"
    assert cell(panel, 2, 1) == mirror  # inverse completion is off: no question, no mirror
    assert_agree(window, panel)
    window.doc.push(RelabelBox(window.doc, 2, "blue bowl"))
    assert panel.model.headerData(1, Qt.Horizontal) == "blue bowl\n#2"
    window.doc.push(DeleteBoxes(window.doc, [3]))
    assert panel.model.ids == [1, 2, 4] and current(panel) == (1, 2)
    assert_agree(window, panel)
    mkey(window, panel, Qt.Key_Z, Qt.ControlModifier)
    assert panel.model.ids == [1, 2, 3, 4] and current(panel) == (1, 2)
    assert_agree(window, panel)
