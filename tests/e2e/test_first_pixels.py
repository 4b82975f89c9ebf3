"""A far jump: the decode goes first, the canvas keeps its last frame until the new pixels come
(the docks repaint after it), the full decode follows the preview at once, the prefetches wait
until that frame is on screen, and yet every panel's state is the new image's the moment the
switch returns."""

import math

from PIL import Image
from PyQt5.QtCore import QSize, Qt
from PyQt5.QtWidgets import QGraphicsItem, QWidget

from labelimg_rel.gui import image_loader
from labelimg_rel.gui.canvas.items import BoxItem, Plate
from labelimg_rel.model import ImageAnnotation
from tests.gui_helpers import key


def photo(path, size=(1600, 1000)) -> str:
    """A JPEG big enough to get a preview."""
    Image.linear_gradient("L").resize(size).convert("RGB").save(path, quality=90)
    return str(path)


def far_image(window) -> str:
    """An image neither shown nor cached, nothing decoding: a true cold jump."""
    window.loader.settle()
    window.loader.clear()
    return next(n for n in reversed(window.dataset.images) if n != window.current)


def followers(window) -> list[QWidget]:
    return [window.relations_panel, window.objects_panel, window.files_panel,
            window.issues_panel, window.matrix_panel, window.pose_panel, window.statusBar()]


def test_a_jump_holds_the_frame_until_its_pixels_and_the_panels_are_current_at_once(
        make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    shown = []
    window.image_shown.connect(shown.append)
    target = far_image(window)
    shown.clear()  # the first frame's pixels, when a loaded machine delivered them only now
    window.open_image(target)
    # Nothing has been decoded or painted yet ...
    assert window.view.frame_held() and not window.view.viewport().updatesEnabled()
    assert not any(w.updatesEnabled() for w in followers(window))
    # ... but every model already is the new image's (keys and clicks act on it).
    ann = window.doc.ann
    assert window.relations_panel.model.ids == list(ann.relations)
    assert window.objects_panel.list.count() == len(ann.boxes)
    assert window.matrix_panel.model.ids == sorted(ann.boxes)
    assert sorted(window.scene.arrows) == sorted(ann.relations)
    assert window.files_panel.view.currentIndex().data(Qt.UserRole) == target
    qtbot.waitUntil(lambda: shown == [target], timeout=25_000)
    assert not window.view.frame_held() and window.view.viewport().updatesEnabled()
    qtbot.waitUntil(lambda: all(w.updatesEnabled() for w in followers(window)), timeout=25_000)
    window.loader.settle()
    assert window.loader.in_flight == set()


def test_a_key_pressed_before_the_pixels_come_acts_on_the_new_image(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    images = window.dataset.images
    window.loader.settle()
    window.loader.clear()
    window.open_image(images[2])
    key(window, Qt.Key_D)  # at once: nothing flushed, nothing waited for
    assert window.current == images[3]
    assert window.relations_panel.model.ids == list(window.doc.ann.relations)
    window.loader.settle()


def test_the_canvas_is_not_held_for_a_cached_image(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.loader.settle()  # the neighbours are prefetched by now
    nxt = window.files_panel.neighbour(window.current, 1)
    assert window.loader.cached(nxt) is not None
    window.open_image(nxt)
    assert not window.view.frame_held()
    assert not window.scene.pixmap_item.pixmap().isNull()  # shown at once


def test_a_hidden_view_holds_nothing(qtbot):
    from labelimg_rel.gui.canvas.scene import AnnotationScene
    from labelimg_rel.gui.canvas.view import CanvasView
    from labelimg_rel.gui.document import AnnotationDocument

    view = CanvasView(AnnotationScene(AnnotationDocument(), []))
    qtbot.addWidget(view)
    dock = QWidget()
    qtbot.addWidget(dock)
    view.switching([dock], hold=True)  # never shown: no paint would ever end a hold
    assert not view.frame_held() and dock.updatesEnabled()


def test_the_sharp_frame_decode_does_not_wait_for_the_preview_paint(tmp_path, qtbot, loader,
                                                                     monkeypatch):
    # The full image follows its preview at once (it used to wait for the preview's paint, and
    # came 3x later than LabelImg's); only the prefetches wait, for the frame or the full image.
    # The loader once waited up to HOLD_S for that paint: made long, the test cannot pass by it.
    monkeypatch.setattr(image_loader, "HOLD_S", 60.0, raising=False)
    loader = loader()
    order = []
    prefetch_started = []
    loader.ready.connect(lambda name, _image, full: order.append((name, full)))
    loader.preview_loaded.connect(
        lambda _name, _image: prefetch_started.append("b.jpg" in loader.in_flight))
    loader.request("a.jpg", photo(tmp_path / "a.jpg"), target=QSize(700, 440), hold=True)
    loader.prefetch([("b.jpg", photo(tmp_path / "b.jpg"))])
    # frame_shown() is never called: the sharp image comes all the same, before the prefetch.
    qtbot.waitUntil(lambda: ("a.jpg", True) in order, timeout=25_000)
    assert order[:2] == [("a.jpg", False), ("a.jpg", True)]
    assert prefetch_started == [False]  # the prefetch waited while a.jpg had no pixels
    loader.settle()
    assert ("b.jpg", True) in order


def test_a_held_decode_finishes_even_if_no_frame_is_ever_shown(tmp_path, qtbot, loader):
    loader = loader()
    with qtbot.waitSignal(loader.loaded, timeout=25_000):
        loader.request("a.jpg", photo(tmp_path / "a.jpg"), target=QSize(700, 440), hold=True)
    loader.prefetch([("b.jpg", photo(tmp_path / "b.jpg"))])
    loader.settle()
    assert set(loader.cache) == {"a.jpg", "b.jpg"} and loader.in_flight == set()


def test_settle_waits_for_work_that_delivering_a_result_starts(tmp_path, qtbot, loader):
    loader = loader()
    loader.request("a.jpg", photo(tmp_path / "a.jpg"), target=QSize(700, 440))
    loader.prefetch([(f"{i}.jpg", photo(tmp_path / f"{i}.jpg")) for i in range(3)])
    loader.settle()  # the prefetches only start once a.jpg's preview is delivered
    assert loader.in_flight == set() and loader.pool.activeThreadCount() == 0
    assert {"a.jpg", "0.jpg", "1.jpg", "2.jpg"} <= set(loader.cache)


def test_boxes_are_painted_from_a_cache_only_when_there_are_many(make_window, tmp_path):
    window = make_window()

    def load(n: int) -> set:
        ann = ImageAnnotation(filename="x.jpg", width=2000, height=2000)
        for i in range(n):
            ann.add_box("cup", (i * 40, 10, i * 40 + 30, 40))
        window.doc.load(ann, "x.jpg", None)
        return {item.cacheMode() for item in window.scene.boxes.values()} | \
            {item.tag.cacheMode() for item in window.scene.boxes.values()}

    assert load(4) == {QGraphicsItem.NoCache}
    assert load(BoxItem.CACHE_MIN_BOXES) == {QGraphicsItem.DeviceCoordinateCache}


def test_a_plates_direction_mark_follows_its_arrow_and_its_text_stays_centred():
    plate = Plate("left of", centred=True, direction=True)
    plate.angle = 0.0
    right = [(p.x(), p.y()) for p in plate._mark()]  # barb, tip, barb, tip, tail
    plate.angle = math.pi / 2
    down = [(p.x(), p.y()) for p in plate._mark()]
    assert right != down
    assert right[1][0] > right[4][0]  # the tip points right
    assert down[1][1] > down[4][1]  # then down
    before = plate._text_at
    plate.set_text("on top of")
    assert plate._text_at != before and plate._mark() is not None


def test_the_background_is_painted_around_the_image_only_and_looks_the_same(
        make_window, tmp_path, monkeypatch):
    from PyQt5.QtGui import QPixmap
    from PyQt5.QtWidgets import QGraphicsView

    from labelimg_rel.gui.canvas.view import CanvasView

    (tmp_path / "img").mkdir()
    photo(tmp_path / "img" / "a.jpg")
    window = make_window(tmp_path / "img")
    window.loader.settle()

    def both() -> tuple:
        ours = window.view.viewport().grab().toImage()
        with monkeypatch.context() as m:
            m.setattr(CanvasView, "drawBackground",
                      lambda self, p, r: QGraphicsView.drawBackground(self, p, r))
            plain = window.view.viewport().grab().toImage()
        return ours, plain

    full = window.scene.pixmap_item.pixmap()
    for pixmap, is_full in ((full, True), (full.scaled(800, 500), False)):  # and a preview
        window.scene.set_pixmap(QPixmap(pixmap), is_full)
        for zoom in (None, 1.6, 0.5):
            if zoom is None:
                window.view.fit_window()
            else:
                window.view.zoom_by(zoom)
            ours, plain = both()
            assert ours == plain


def test_a_held_key_decodes_no_full_image_of_the_frames_it_passes(tmp_path, qtbot, loader):
    # Shown requests hard on each other's heels (a held D): a frame passed gets its preview at
    # most, never its full decode; the last one's comes once the key is let go.
    loader = loader()
    order = []
    loader.ready.connect(lambda name, _image, full: order.append((name, full)))
    paths = {f"{i}.jpg": photo(tmp_path / f"{i}.jpg") for i in range(4)}
    for i, (name, path) in enumerate(paths.items()):
        loader.request(name, path, target=QSize(700, 440), hold=True, held=i > 0)
    qtbot.waitUntil(lambda: ("3.jpg", True) in order, timeout=25_000)  # let go: sharp
    loader.settle()
    assert {n for n, full in order if full} <= {"0.jpg", "3.jpg"}, order  # 0: a press


def test_stepping_onto_a_cached_frame_drops_the_decode_of_the_frame_passed(tmp_path, qtbot,
                                                                           loader):
    loader = loader()
    order = []
    loader.ready.connect(lambda name, _image, full: order.append((name, full)))
    paths = {f"{i}.jpg": photo(tmp_path / f"{i}.jpg") for i in range(3)}
    loader.request("0.jpg", paths["0.jpg"], target=QSize(700, 440), hold=True)
    loader.settle()
    loader.request("1.jpg", paths["1.jpg"], target=QSize(700, 440), hold=True,
                   held=True)  # a held key's: ...
    qtbot.waitUntil(lambda: ("1.jpg", False) in order, timeout=25_000)  # ... preview only
    loader.showing("0.jpg")  # back onto a cached frame before the key was let go
    qtbot.wait(200)  # the key was let go
    loader.settle()
    assert ("1.jpg", True) not in order and loader.in_flight == set()
