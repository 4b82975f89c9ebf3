"""A folder without images is open, and the status bar says so: its session label named "No
folder open" (an empty Dataset is falsy, and the label read it as none), the message named the
folder as typed ("No images in empty") with no word on what counts or what to do, and the zoom
label showed 1582 % of no image."""

import os

from labelimg_rel.gui.image_opening import no_images_text


def test_an_empty_folder_is_named_in_the_status_bar(make_window, tmp_path, monkeypatch, qtbot):
    (tmp_path / "empty").mkdir()
    monkeypatch.chdir(tmp_path)
    window = make_window("empty")  # as typed on the command line: a relative folder
    label = window.session.label
    assert label.text() != "No folder open"
    assert str(tmp_path / "empty") in label.toolTip()  # Images: <the folder>, in full
    message = window.statusBar().currentMessage()
    assert message == no_images_text("empty")
    assert f"in {os.path.join(str(tmp_path), 'empty')}: Ctrl+U opens another folder" in message
    assert "jpg" in message and "png" in message
    assert window.zoom_label.text() == ""  # no image, no zoom figure
    window.statusBar().clearMessage()  # the message gone, the paths have the room
    qtbot.waitUntil(lambda: label.text().startswith("Images: "))


def test_the_zoom_figure_goes_with_the_image(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    assert window.zoom_label.text().endswith("%")
    (tmp_path / "none").mkdir()
    window.open_dir(str(tmp_path / "none"))
    assert window.zoom_label.text() == ""
    window.view.fit_window()  # Ctrl+F on nothing
    assert window.zoom_label.text() == ""
