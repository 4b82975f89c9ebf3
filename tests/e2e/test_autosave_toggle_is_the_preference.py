"""Autosave lives in one place, the preference: the menu toggle shows it, and turning the toggle
off (by a click or by code) is what the save before leaving an image and the next launch
follow."""

from conftest import make_image
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QMessageBox


def _folder(tmp_path):
    for name in ("a.png", "b.png"):
        make_image(tmp_path / "img" / name, (320, 240))
    return tmp_path / "img"


def test_autosave_turned_off_by_code_is_what_the_next_window_starts_with(make_window,
                                                                          tmp_path):
    window = make_window(_folder(tmp_path))
    window.acts.autosave.setChecked(False)
    assert window.prefs.autosave is False
    assert make_window().acts.autosave.isChecked() is False


def test_autosave_turned_off_in_the_model_unchecks_the_toggle_and_leaving_asks(make_window,
                                                                               tmp_path):
    window = make_window(_folder(tmp_path))
    window.autosave.set(False)
    assert window.acts.autosave.isChecked() is False
    window.doc.ann.verified = False
    window.editor.toggle_verified()  # an edit: the image is dirty
    assert window.doc.is_dirty()
    asked: list[str] = []

    def answer() -> None:
        box = QApplication.activeModalWidget()
        if isinstance(box, QMessageBox):
            asked.append(box.windowTitle())
            box.button(QMessageBox.Cancel).click()
        else:
            QTimer.singleShot(20, answer)

    QTimer.singleShot(0, answer)
    QTest.keyClick(window.view.viewport(), Qt.Key_D)
    assert asked == ["Unsaved changes"]
    assert window.current == "a.png"  # Cancel: the user stays on the image
    assert not (tmp_path / "img" / "a.xml").exists()


def test_autosave_on_saves_silently_on_leaving(make_window, tmp_path):
    window = make_window(_folder(tmp_path))
    assert window.autosave.on and window.acts.autosave.isChecked()
    window.editor.toggle_verified()
    QTest.keyClick(window.view.viewport(), Qt.Key_D)
    assert window.current == "b.png"
    assert (tmp_path / "img" / "a.xml").exists()
