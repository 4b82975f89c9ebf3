"""Opening a folder that is not there says "no such folder", as the CLI does: the window said
"is not a folder", which reads as if something were there; a file given as the folder says so."""

from PyQt5.QtWidgets import QApplication, QMessageBox


def _open(window, path) -> tuple[bool, str]:
    """The error box's title and text (it opens without blocking), closed after."""
    opened = window.open_dir(str(path))
    boxes = [w for w in QApplication.topLevelWidgets()
             if isinstance(w, QMessageBox) and w.isVisible()]
    assert boxes, "the window said nothing"
    said = f"{boxes[-1].windowTitle()}: {boxes[-1].text()}"
    assert window.statusBar().currentMessage().startswith(said.splitlines()[0])
    for box in boxes:
        box.close()
    return opened, said


def test_a_mistyped_folder_is_called_no_such_folder(make_window, tmp_path, qtbot):
    window = make_window()
    opened, said = _open(window, tmp_path / "frmaes")
    assert not opened
    assert "frmaes" in said and "no such folder" in said


def test_a_file_given_as_the_folder_is_called_a_file(make_window, tmp_path, qtbot):
    window = make_window()
    (tmp_path / "frames.txt").write_text("not images\n")
    opened, said = _open(window, tmp_path / "frames.txt")
    assert not opened
    assert "is a file, expected a folder" in said
