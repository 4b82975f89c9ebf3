"""A relaunch (or reopening the folder) shows the image the user was on, not the first one."""

from gui_helpers import key
from PyQt5.QtCore import Qt

from labelimg_rel.gui.app import create_window


def test_relaunch_opens_the_image_the_user_was_on(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    for _ in range(3):
        key(window, Qt.Key_D)
    assert window.current == images[3]
    window.close()
    assert not window.isVisible()
    again = create_window()  # `labelimg-rel` without arguments: the last folder
    qtbot.addWidget(again)
    try:
        assert again.dataset is not None and again.current == images[3]
    finally:
        again.close()
        again.loader.shutdown()


def test_reopening_a_folder_goes_back_to_its_image(make_window, demo_data, tmp_path):
    from tests.conftest import make_image

    other = tmp_path / "other"
    make_image(other / "a.png")
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    window.open_image(images[4])
    assert window.open_dir(str(other))
    assert window.current == "a.png"
    assert window.open_dir(demo_data["images"], demo_data["labels"])
    assert window.current == images[4]


def test_a_remembered_image_that_is_gone_opens_the_first(make_window, demo_data):
    import os

    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    window.open_image(images[2])
    window.close()
    os.remove(os.path.join(demo_data["images"], images[2]))
    again = make_window(demo_data["images"], demo_data["labels"])
    assert again.current == images[0]
