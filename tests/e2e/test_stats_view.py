"""View → Dataset Statistics: the painted charts hold the counts ``dataset_stats`` gives (and a
hand count), Refresh after an edit shows the new counts, and Save as PNG writes the PNG."""

from pathlib import Path

from PIL import Image
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtWidgets import QApplication, QMessageBox

from labelimg_rel.gui.panels.stats_dialog import StatsDialog, chart_model
from labelimg_rel.stats import dataset_stats
from tests.gui_helpers import Answers, key
from tests.unit.test_stats import _dataset as hand_counted_folder


def open_stats(window, qtbot) -> StatsDialog:
    window.acts.stats.trigger()
    dlg = window.stats_dialog
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not None, timeout=20000)
    return dlg


def refresh(dlg, qtbot) -> None:
    old = dlg.stats
    dlg.refresh_button.click()
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not old, timeout=20000)


def painted(dlg) -> dict[str, list[tuple[str, int]]]:
    """The bars each chart widget holds and paints."""
    return {chart.section.key: chart.section.bars for chart in dlg.charts}


def answer_overwrite(button) -> list[str]:
    """Answer the file dialog's own "replace it?" question (asked inside its accept, where
    Answers cannot reach); after No the user cancels the file dialog."""
    seen: list[str] = []

    def act() -> None:
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(10, act)
            return
        seen.append(box.text())
        box.button(button).click()
        if button == QMessageBox.No:
            QTimer.singleShot(10, lambda: QApplication.activeModalWidget().reject())

    QTimer.singleShot(0, act)
    return seen


def test_the_charts_show_dataset_stats_of_the_demo(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.load_poses(demo_data["poses"])
    dlg = open_stats(window, qtbot)
    assert dlg.isVisible() and not dlg.isModal()
    session = window.pose_panel.session
    expected = dataset_stats(window.dataset, window.labels, poses=session.track,
                             tolerance_ms=session.tolerance_ms)
    assert dlg.stats.to_json() == expected.to_json()
    assert dlg.sections == chart_model(expected)
    bars = painted(dlg)
    assert bars["classes"] == expected.classes.most_common()
    assert bars["predicates"] == expected.predicates.most_common()
    assert bars["triples"] == [(f"{s} · {p} · {o}", n)
                               for (s, p, o), n in expected.triples.most_common(15)]
    assert sum(n for _l, n in bars["boxes"]) == expected.labelled
    assert f"{expected.poses_matched} of 6 with a matched pose" in dlg.summary.text()
    assert dlg.width() <= 1366 and dlg.height() <= 768
    assert all(chart.height() > 0 and chart.isVisible() for chart in dlg.charts)


def test_the_charts_match_a_hand_count(make_window, tmp_path, qtbot):
    folder = hand_counted_folder(tmp_path)
    window = make_window(folder)
    dlg = open_stats(window, qtbot)
    bars = painted(dlg)
    assert bars["classes"] == [("cup", 3), ("robot", 2)]
    assert bars["predicates"] == [("left of", 4), ("right of", 1)]
    assert sorted(bars["triples"]) == sorted([
        ("cup · left of · cup", 1), ("cup · left of · robot", 2),
        ("robot · right of · cup", 1), ("robot · left of · cup", 1)])
    assert bars["boxes"] == [("2 boxes", 1), ("3 boxes", 1)]
    assert bars["relations"] == [("2 relations", 1), ("3 relations", 1)]
    predicates = next(c.section for c in dlg.charts if c.section.key == "predicates")
    assert predicates.note == ("'left of' is 80 % of relations; 1 predicate covers 50 %, "
                               "2 cover 90 %")
    assert predicates.marks == {0: "50 %"}  # the head alone covers half
    text = dlg.summary.text()
    # Both labelled images have issues with the window's label set: "cup" and "robot" are not
    # among its classes, and the second also contradicts itself. The file list agrees.
    assert "5 images" in text and "2 labelled, 1 verified, 2 with issues, 1 unreadable" in text
    infos = window.files_panel.model.infos
    assert sum(1 for info in infos.values() if info.issues) == 2
    assert "5 boxes, 5 relations" in text


def test_refresh_after_an_edit_and_save_updates_the_counts(make_window, tmp_path, qtbot):
    window = make_window(hand_counted_folder(tmp_path))
    dlg = open_stats(window, qtbot)
    robot = next(b.id for b in window.doc.ann.boxes.values() if b.label == "robot")
    window.scene.select_only([robot])
    key(window, Qt.Key_Delete)  # the robot box and its two relations
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert not window.doc.is_dirty()
    refresh(dlg, qtbot)
    bars = painted(dlg)
    assert bars["classes"] == [("cup", 3), ("robot", 1)]
    assert bars["predicates"] == [("left of", 3)]
    assert not dlg.note.isVisible()


def test_unsaved_edits_are_saved_first_or_noted(make_window, tmp_path, qtbot):
    window = make_window(hand_counted_folder(tmp_path), autosave=True)
    dlg = open_stats(window, qtbot)
    window.scene.select_only([next(iter(window.doc.ann.boxes))])
    key(window, Qt.Key_Delete)
    refresh(dlg, qtbot)  # autosave: saved, then counted
    assert not window.doc.is_dirty() and not dlg.note.isVisible()
    assert sum(n for _l, n in painted(dlg)["classes"]) == 4

    window.acts.autosave.trigger()  # off: the window asks; Cancel keeps the edit unsaved
    window.scene.select_only([next(iter(window.doc.ann.boxes))])
    key(window, Qt.Key_Delete)
    answers = Answers(QMessageBox.Cancel)
    refresh(dlg, qtbot)
    assert answers.done and window.doc.is_dirty()
    assert dlg.note.isVisible() and "not counted" in dlg.note.text()
    assert sum(n for _l, n in painted(dlg)["classes"]) == 4  # the files on disk
    window.doc.mark_saved()


def test_save_as_png_writes_the_png_and_asks_before_replacing(make_window, demo_data, qtbot,
                                                              tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    dlg = open_stats(window, qtbot)
    out = tmp_path / "charts.png"
    answers = Answers(out)
    dlg.png_button.click()
    assert answers.done, answers.seen
    with Image.open(out) as img:
        assert img.format == "PNG" and img.width == 900

    out.write_bytes(b"mine")  # an existing file: replaced only when the user says yes
    answers, asked = Answers(out), answer_overwrite(QMessageBox.No)
    dlg.png_button.click()
    assert answers.done and asked and "already exists" in asked[0], asked
    assert out.read_bytes() == b"mine"
    answers, asked = Answers(out), answer_overwrite(QMessageBox.Yes)
    dlg.png_button.click()
    assert answers.done and asked
    with Image.open(out) as img:
        assert img.format == "PNG"


def test_a_second_refresh_and_closing_stop_a_read_in_flight(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    dlg = open_stats(window, qtbot)
    dlg.refresh()
    dlg.refresh()  # the first read is stopped, only the second one's figures arrive
    qtbot.waitUntil(lambda: dlg.reading is None, timeout=20000)
    assert dlg.stats is not None and dlg.refresh_button.isEnabled()
    dlg.refresh()
    window.close()  # stops the read; nothing arrives after the window is gone
    assert dlg.reading is None


def test_screenshot_fits_and_is_painted(make_window, demo_data, qtbot, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    dlg = open_stats(window, qtbot)
    shot = tmp_path / "stats.png"
    assert dlg.grab().save(str(shot))
    with Image.open(shot) as img:
        assert img.width <= 1366 and img.height <= 768
        colours = {c for _n, c in img.convert("RGB").getcolors(1 << 16) or []}
    assert (70, 130, 180) in colours and (60, 160, 90) in colours  # class and predicate bars
    assert Path(shot).stat().st_size > 5000
