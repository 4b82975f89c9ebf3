"""The keyboard traps a new user fell into, each replayed with real key and mouse events."""

from PyQt5.QtCore import QEvent, QPointF, QRect, Qt, QTimer
from PyQt5.QtGui import QMouseEvent
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import click, click_box, key, to_view


def _window(make_window, tmp_path, n_images=1):
    """Three boxes in a row on each of ``n_images`` images; inverse completion off."""
    for i in range(n_images):
        make_image(tmp_path / "img" / f"a{i}.png", (600, 400))
        ann = ImageAnnotation(filename=f"a{i}.png", width=600, height=400)
        for j, label in enumerate(("red container", "orange container", "robot manipulator")):
            ann.add_box(label, (40 + 180 * j, 150, 140 + 180 * j, 250))
        write_voc(ann, tmp_path / "img" / f"a{i}.xml")
    window = make_window(tmp_path / "img")
    if window.acts.inverse.isChecked():
        window.acts.inverse.trigger()
    return window


def _relations(window):
    return sorted(r.key for r in window.doc.ann.relations.values())


def _undo_texts(window):
    stack = window.doc.undo_stack
    return [stack.text(i) for i in range(stack.count())]


def test_predicate_button_leaves_the_keys_with_the_canvas(make_window, tmp_path):
    window = _window(make_window, tmp_path, n_images=2)
    click_box(window, 1)
    click_box(window, 2)
    button = next(b for b in window.relations_panel.predicate_buttons if "left of" in b.text())
    QTest.mouseClick(button, Qt.LeftButton)
    QTest.qWait(20)
    assert _relations(window) == [(1, "left of", 2)]
    focus = QApplication.focusWidget()
    assert focus is window.view, focus
    # The next D is the next-image key, not a letter typed into the file filter.
    QTest.keyClick(focus, Qt.Key_D)
    assert window.files_panel.filter.text() == ""
    assert window.files_panel.visible_names() == ["a0.png", "a1.png"]
    assert window.current == "a1.png"
    # W still starts a box, G still suggests.
    QTest.keyClick(QApplication.focusWidget(), Qt.Key_W)
    assert window.scene.drawing
    QTest.keyClick(QApplication.focusWidget(), Qt.Key_Escape)
    QTest.keyClick(QApplication.focusWidget(), Qt.Key_G)
    assert window.suggestions


def test_file_filter_gives_the_keys_back_on_enter(make_window, tmp_path):
    window = _window(make_window, tmp_path, n_images=2)
    flt = window.files_panel.filter
    QTest.mouseClick(flt, Qt.LeftButton)
    QTest.keyClicks(flt, "a")
    QTest.keyClick(flt, Qt.Key_Return)
    assert QApplication.focusWidget() is window.view
    QTest.keyClick(window.view, Qt.Key_D)
    assert flt.text() == "a" and window.current == "a1.png"


def test_with_a_relation_selected_a_predicate_changes_it(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)  # 1 left of 2
    assert _relations(window) == [(1, "left of", 2)]
    window.relations_panel.table.selectRow(0)  # the relation, picked in the table
    key(window, Qt.Key_3)
    assert _relations(window) == [(1, "above", 2)]  # changed, no second relation
    below = next(b for b in window.relations_panel.predicate_buttons if "below" in b.text())
    QTest.mouseClick(below, Qt.LeftButton)
    assert _relations(window) == [(1, "below", 2)]
    # Clicking the arrow's plate on the canvas selects it too.
    rect = window.scene.ensure_layout().plate_rects[1]
    click(window, rect.center().x(), rect.center().y())
    assert window.scene.selected_relation_ids() == [1]
    key(window, Qt.Key_2)
    assert _relations(window) == [(1, "right of", 2)]
    assert len(window.doc.ann.relations) == 1


def _drag_a_box(window, qtbot, escape: bool) -> list[str]:
    """W, drag from (300, 20) to (380, 90), Esc first when ``escape``, release: the titles of
    the modal dialogs that came (each rejected), watched from the release until the canvas has
    painted the result and half a second more (the label question comes within the release)."""
    seen: list[str] = []
    key(window, Qt.Key_W)
    vp = window.view.viewport()
    p0, p1 = to_view(window, 300, 20), to_view(window, 380, 90)
    QTest.mousePress(vp, Qt.LeftButton, Qt.NoModifier, p0)
    QApplication.sendEvent(vp, QMouseEvent(QEvent.MouseMove, QPointF(p1), Qt.LeftButton,
                                           Qt.LeftButton, Qt.NoModifier))
    if escape:
        QTest.keyClick(window.view, Qt.Key_Escape)

    def watch() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is not None:
            seen.append(dlg.windowTitle())
            dlg.reject()

    timer = QTimer()
    timer.timeout.connect(watch)
    timer.start(5)
    QTest.mouseRelease(vp, Qt.LeftButton, Qt.NoModifier, p1)
    painted: list[int] = []
    window.view.after_paint(lambda: painted.append(1))
    window.view.viewport().update()
    qtbot.waitUntil(lambda: bool(painted), timeout=10_000)
    QTest.qWait(500)
    timer.stop()
    return seen


def test_escape_during_a_box_drag_cancels_it(make_window, tmp_path, qtbot):
    window = _window(make_window, tmp_path)
    # The watch is long enough to see the label question when the drag is not cancelled...
    assert len(_drag_a_box(window, qtbot, escape=False)) == 1
    assert len(window.doc.ann.boxes) == 3  # (the question was dismissed: no box)
    # ... and with Esc no question comes at all.
    seen = _drag_a_box(window, qtbot, escape=True)
    assert seen == [] and len(window.doc.ann.boxes) == 3
    vp = window.view.viewport()
    assert not window.scene.drawing
    assert window.statusBar().currentMessage() != "Drag a box on the image (Esc cancels)"
    # Esc while moving a box puts it back and pushes nothing.
    before = window.doc.ann.boxes[1].rect
    click_box(window, 1)
    box = window.doc.ann.boxes[1]
    start = to_view(window, box.center[0], box.ymin + 20)
    QTest.mousePress(vp, Qt.LeftButton, Qt.NoModifier, start)
    QApplication.sendEvent(vp, QMouseEvent(QEvent.MouseMove, QPointF(start.x() + 60, start.y()
                                                                     + 30), Qt.LeftButton,
                                           Qt.LeftButton, Qt.NoModifier))
    QTest.keyClick(window.view, Qt.Key_Escape)
    QTest.mouseRelease(vp, Qt.LeftButton, Qt.NoModifier, start)
    assert window.doc.ann.boxes[1].rect == before
    assert window.doc.undo_stack.count() == 0


def test_status_messages_and_file_counts_stay_current(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    from tests.gui_helpers import draw_box

    draw_box(window, "red container", (250, 20), (330, 100))
    message = window.statusBar().currentMessage()
    assert "Drag a box" not in message and "Created box #4" in message
    key(window, Qt.Key_G)
    n = len(window.suggestions)
    assert f"{n} suggestion(s)" in window.statusBar().currentMessage()
    rect = window.scene.ensure_layout().pending_rects[window.suggestions.pairs()[0]]
    click(window, rect.center().x(), rect.center().y())
    assert f"{n - 1} suggestion(s) left" in window.statusBar().currentMessage()
    key(window, Qt.Key_Escape)
    # A contradiction: the file list counts it at once, before any save.
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_1)
    click_box(window, 1)
    click_box(window, 2)
    key(window, Qt.Key_2)
    info = window.files_panel.model.infos["a0.png"]
    assert info.issues >= 1 and info.boxes == 4
    assert "issue" in window.files_panel.model.data(window.files_panel.model.index(0))


def _answer_and_measure(result: dict, keys=(Qt.Key_Return,)) -> None:
    """Answer the next picker after noting where it is and what it preselected."""

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if dlg is None or not dlg.isVisible():
            QTimer.singleShot(10, act)
            return
        QTest.qWait(10)
        result["geometry"] = dlg.frameGeometry()
        item = dlg.list.currentItem()
        result["current"] = item.data(Qt.UserRole) if item is not None else None
        for k in keys:
            QTest.keyClick(dlg.focusWidget() or dlg, k)

    QTimer.singleShot(0, act)


def _screen_rect(window, box_id) -> QRect:
    r = window.view.mapFromScene(window.scene.boxes[box_id].scene_rect_now()).boundingRect()
    return QRect(window.view.viewport().mapToGlobal(r.topLeft()), r.size())


def test_pickers_open_beside_the_boxes_with_the_geometric_guess(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    window.resize(800, 600)  # the offscreen screen's size
    QTest.qWait(20)
    window.view.fit_window()
    click_box(window, 3)
    click_box(window, 1)
    result: dict = {}
    _answer_and_measure(result)
    key(window, Qt.Key_R)
    assert result["current"] == "right of"  # robot #3 is right of red #1: the layout's guess
    assert _relations(window) == [(3, "right of", 1)]
    for bid in (1, 3):
        assert not result["geometry"].intersects(_screen_rect(window, bid))
    # The label picker of a new box keeps clear of the box being labelled.
    result = {}
    _answer_and_measure(result)
    key(window, Qt.Key_W)
    from tests.gui_helpers import drag

    drag(window, (250, 20), (330, 120))
    drawn = window.doc.ann.boxes[4]
    r = window.view.mapFromScene(QPointF(drawn.xmin, drawn.ymin)), \
        window.view.mapFromScene(QPointF(drawn.xmax, drawn.ymax))
    on_screen = QRect(window.view.viewport().mapToGlobal(r[0]),
                      window.view.viewport().mapToGlobal(r[1]))
    assert not result["geometry"].intersects(on_screen)


def test_nudge_and_duplicate_of_several_boxes_are_one_undo_step(make_window, tmp_path):
    window = _window(make_window, tmp_path)
    window.scene.select_only([1, 2])  # as a rubber band or Ctrl+click would
    before = {b: window.doc.ann.boxes[b].rect for b in (1, 2)}
    key(window, Qt.Key_Right)
    key(window, Qt.Key_Right)
    key(window, Qt.Key_Down, Qt.ShiftModifier)
    for b in (1, 2):
        x1, y1, x2, y2 = before[b]
        assert window.doc.ann.boxes[b].rect == (x1 + 2, y1 + 10, x2 + 2, y2 + 10)
    assert _undo_texts(window) == ["Nudge 2 boxes"]
    window.acts.undo.trigger()
    assert {b: window.doc.ann.boxes[b].rect for b in (1, 2)} == before
    window.scene.select_only([1, 2])
    key(window, Qt.Key_D, Qt.ControlModifier)
    assert len(window.doc.ann.boxes) == 5
    assert _undo_texts(window)[-1] == "Duplicate 2 boxes"
    window.acts.undo.trigger()
    assert len(window.doc.ann.boxes) == 3
