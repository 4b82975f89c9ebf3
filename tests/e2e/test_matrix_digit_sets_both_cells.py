"""A digit on an existing matrix cell changes it and its mirror cell at once when inverse
completion is on: one undo step, the status bar says what changed, and no modal question."""

from gui_helpers import key
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtWidgets import QApplication

CORRECT_FRAME = 5  # demo frame whose 12 relations are all right


def _watch_for_dialogs() -> tuple[list, QTimer]:
    """Any modal dialog that opens is noted (and closed, so a failing test cannot hang)."""
    seen: list = []

    def look() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is not None:
            seen.append(dlg.windowTitle())
            dlg.reject()

    timer = QTimer()
    timer.timeout.connect(look)
    timer.start(5)
    return seen, timer


def test_a_digit_on_an_existing_cell_changes_it_and_its_mirror_in_one_step(make_window,
                                                                          demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    assert window.acts.inverse.isChecked()
    window.acts.matrix.trigger()
    panel, ann = window.matrix_panel, window.doc.ann
    rel = next(r for r in ann.relations.values() if r.predicate == "left of")
    s, o = rel.subject_id, rel.object_id
    mirror = ann.find_relation(o, "right of", s)
    assert mirror is not None
    panel.select_pair(s, o)
    seen, timer = _watch_for_dialogs()
    try:
        key(window, Qt.Key_3, widget=panel.view)  # 3 = "above"
    finally:
        timer.stop()
    assert seen == []  # no "Also change the inverse?" question
    assert ann.relations[rel.id].predicate == "above"
    assert ann.relations[mirror.id].predicate == "below"
    index, mirror_index = panel.model.index_of(s, o), panel.model.index_of(o, s)
    assert index.data() == "above" and mirror_index.data() == "below"
    assert window.doc.undo_stack.count() == 1
    message = window.statusBar().currentMessage()
    assert f"#{rel.id}" in message and f"#{mirror.id}" in message
    assert "above" in message and "below" in message
    key(window, Qt.Key_Z, Qt.ControlModifier, widget=panel.view)
    assert ann.relations[rel.id].predicate == "left of"
    assert ann.relations[mirror.id].predicate == "right of"
    assert window.doc.undo_stack.index() == 0


def test_with_inverse_completion_off_only_the_cell_changes(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.open_image(window.dataset.images[CORRECT_FRAME])
    window.acts.inverse.trigger()
    assert not window.acts.inverse.isChecked()
    window.acts.matrix.trigger()
    panel, ann = window.matrix_panel, window.doc.ann
    rel = next(r for r in ann.relations.values() if r.predicate == "left of")
    mirror = ann.find_relation(rel.object_id, "right of", rel.subject_id)
    panel.select_pair(rel.subject_id, rel.object_id)
    seen, timer = _watch_for_dialogs()
    try:
        key(window, Qt.Key_3, widget=panel.view)
    finally:
        timer.stop()
    assert seen == []
    assert ann.relations[rel.id].predicate == "above"
    assert ann.relations[mirror.id].predicate == "right of"
    assert window.doc.undo_stack.count() == 1


def test_an_empty_mirror_cell_gets_the_inverse_in_the_same_step(make_window, tmp_path):
    from labelimg_rel.formats.voc import write_voc
    from labelimg_rel.model import ImageAnnotation
    from tests.conftest import make_image

    make_image(tmp_path / "img" / "a.png", (600, 400))
    ann = ImageAnnotation(filename="a.png", width=600, height=400)
    ann.add_box("red container", (40, 150, 140, 250))
    ann.add_box("orange container", (300, 150, 400, 250))
    ann.add_relation(1, "left of", 2)  # no inverse: the mirror cell is empty
    write_voc(ann, tmp_path / "img" / "a.xml")
    window = make_window(tmp_path / "img")
    window.acts.matrix.trigger()
    panel = window.matrix_panel
    panel.select_pair(1, 2)
    seen, timer = _watch_for_dialogs()
    try:
        key(window, Qt.Key_3, widget=panel.view)
    finally:
        timer.stop()
    assert seen == []
    keys = sorted(r.key for r in window.doc.ann.relations.values())
    assert keys == [(1, "above", 2), (2, "below", 1)]
    assert panel.model.index_of(2, 1).data() == "below"
    assert window.doc.undo_stack.count() == 1
    assert "mirror" in window.statusBar().currentMessage()
    key(window, Qt.Key_Z, Qt.ControlModifier, widget=panel.view)
    assert sorted(r.key for r in window.doc.ann.relations.values()) == [(1, "left of", 2)]
