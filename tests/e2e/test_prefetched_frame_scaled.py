"""A D onto a prefetched frame: the neighbour was decoded and scaled to the view's zoom off the
GUI thread, so the canvas shows that ready frame (its first paint is a blit, not a smooth scale
of two megapixels); zooming brings the full image back, sharp at the new zoom."""

from gui_helpers import key
from PIL import Image
from PyQt5.QtCore import QSize, Qt

from labelimg_rel.gui.image_loader import view_target


def folder(tmp_path, n: int = 3) -> tuple[str, str]:
    images, labels = tmp_path / "images", tmp_path / "labels"
    images.mkdir()
    labels.mkdir()
    for i in range(n):
        # 1920x1080 with detail (a gradient plus a grid), so a wrong scale shows in pixels.
        im = Image.linear_gradient("L").resize((1920, 1080)).convert("RGB")
        for x in range(0, 1920, 40):
            for y in range(1080):
                im.putpixel((x, y), (255, 40 * i % 256, 0))
        im.save(images / f"{i}.jpg", quality=92)
    return str(images), str(labels)


def test_a_prefetched_frame_arrives_scaled_to_the_zoom(make_window, tmp_path, qtbot):
    window = make_window(*folder(tmp_path))
    window.loader.settle()  # the neighbours are decoded (and scaled) by now
    zoom = window.view.zoom()
    assert zoom < 1  # a full-HD frame fits the window shrunk
    nxt = window.files_panel.neighbour(window.current, 1)
    assert window.loader.scaled_for(nxt, zoom) is not None
    key(window, Qt.Key_D)
    assert window.current == nxt
    shown = window.scene.pixmap_item.pixmap()
    assert shown.size() == view_target(QSize(1920, 1080), zoom)  # device-sized, not full
    # It covers the image's rect (the boxes' coordinates) all the same.
    rect = window.scene.pixmap_item.sceneBoundingRect()
    assert abs(rect.width() - 1920) < 1 / zoom + 1e-6
    assert abs(rect.height() - 1080) < 1 / zoom + 1e-6
    assert window.scene.sceneRect().size().toSize() == QSize(1920, 1080)
    # Its pixels are the image's: the canvas shows the frame, not a grey or stale one.
    grab = window.view.viewport().grab().toImage()
    centre = window.view.mapFromScene(960.0, 540.0)
    assert grab.pixelColor(centre).lightness() > 60


def test_zooming_a_prescaled_frame_brings_the_full_image_back(make_window, tmp_path, qtbot):
    window = make_window(*folder(tmp_path))
    window.loader.settle()
    key(window, Qt.Key_D)
    assert window.scene.pixmap_item.pixmap().width() < 1920
    window.view.zoom_by(2.0)
    assert window.scene.pixmap_item.pixmap().size() == QSize(1920, 1080)
    assert window.scene.pixmap_item.transform().isIdentity()


def test_a_frame_prefetched_at_another_zoom_is_shown_in_full(make_window, tmp_path, qtbot):
    window = make_window(*folder(tmp_path))
    window.loader.settle()
    window.view.zoom_by(1.3)  # after the prefetch: its scaled frames are for the old zoom
    key(window, Qt.Key_D)
    assert window.scene.pixmap_item.pixmap().size() == QSize(1920, 1080)


def test_a_resized_window_rescales_the_prefetched_frames(make_window, tmp_path, qtbot):
    window = make_window(*folder(tmp_path, n=4))
    window.loader.settle()
    key(window, Qt.Key_D)
    window.loader.settle()  # 2.jpg is cached, scaled to this zoom
    old = window.view.zoom()
    window.resize(window.width() - 300, window.height() - 200)
    qtbot.waitUntil(lambda: window.view.zoom() != old)  # the fit follows the window
    key(window, Qt.Key_D)  # its frame was scaled for the old zoom: drawn from the full image
    window.loader.settle()  # ... and the cached neighbours are scaled again, to the new one
    key(window, Qt.Key_D)
    assert window.scene.pixmap_item.pixmap().size() == \
        view_target(QSize(1920, 1080), window.view.zoom())
