"""An error box shows its text as plain text: a foreign annotation file's reason ("root element
is <html>, expected <annotation>") kept its tags and its paragraphs. Read as rich text (Qt's
guess for any text with a tag in it), the box said "root element is , expected The image
opens..." and the user never learnt what the file was."""

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QApplication, QLabel, QMessageBox

from tests.conftest import make_image


def test_error_box_shows_the_files_words_as_written(make_window, tmp_path, qtbot):
    images = tmp_path / "foreign"
    make_image(images / "a.jpg")
    (images / "a.xml").write_text("<html><body>not voc</body></html>")
    window = make_window(str(images))
    qtbot.waitUntil(lambda: isinstance(QApplication.activeModalWidget(), QMessageBox)
                    or window.last_error is not None)
    boxes = [w for w in QApplication.topLevelWidgets()
             if isinstance(w, QMessageBox) and w.isVisible()]
    assert boxes, "the unreadable file is reported in a box"
    box = boxes[0]
    label = next(lab for lab in box.findChildren(QLabel) if "a.xml" in lab.text())
    shown = label.text()
    assert "root element is <html>, expected <annotation>" in shown
    assert "\n\nThe image opens unlabelled and read-only" in shown
    # drawn as given: as markup (Qt's AutoText guess) "<html>" vanished and the lines ran on
    assert label.textFormat() == Qt.PlainText
    box.accept()


def test_save_questions_show_the_reason_as_written(make_window, demo_data):
    from PyQt5.QtCore import QTimer

    from labelimg_rel.gui.save_dialogs import CANCEL, ask_save_failed

    window = make_window(demo_data["images"], demo_data["labels"])
    reason = "labels/a.xml: root element is <html>, expected <annotation>"
    seen: list[tuple[int, str]] = []

    def look() -> None:
        box = QApplication.activeModalWidget()
        if not isinstance(box, QMessageBox):
            QTimer.singleShot(10, look)
            return
        seen.append((box.textFormat(), box.text()))
        box.reject()  # Esc: Cancel

    QTimer.singleShot(0, look)
    assert ask_save_failed(window, "a.jpg", reason) == CANCEL
    assert seen and seen[0][0] == Qt.PlainText and reason in seen[0][1]
