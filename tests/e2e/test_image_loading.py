"""Images decode off the UI thread; neighbours are prefetched into a bounded cache."""

from PyQt5.QtCore import Qt
from PyQt5.QtGui import QImage

from labelimg_rel.dataset import Status
from tests.conftest import make_image
from tests.gui_helpers import key


def test_pixels_arrive_and_neighbours_are_prefetched(make_window, demo_data, qtbot):
    window = make_window(demo_data["images"], demo_data["labels"])
    names = window.dataset.images
    qtbot.waitUntil(lambda: not window.scene.pixmap_item.pixmap().isNull())
    assert window.scene.pixmap_item.pixmap().width() == 480
    qtbot.waitUntil(lambda: window.loader.cached(names[1]) is not None)  # next one prefetched
    with qtbot.waitSignal(window.image_shown, timeout=5000) as blocker:
        key(window, Qt.Key_D)
    assert blocker.args == [names[1]]


def test_cache_stays_within_its_byte_budget(tmp_path, qtbot, loader):
    one = QImage(100, 100, QImage.Format_RGB32).sizeInBytes()
    loader = loader(budget_bytes=3 * one)
    for i in range(6):
        make_image(tmp_path / f"{i}.png", (100, 100))
        with qtbot.waitSignal(loader.loaded, timeout=5000):
            loader.request(f"{i}.png", str(tmp_path / f"{i}.png"))
    assert list(loader.cache) == ["3.png", "4.png", "5.png"]
    assert loader.cache_bytes() <= 3 * one


def test_shutdown_drops_the_queue_and_ignores_late_results(tmp_path, qtbot, loader):
    loader = loader()
    got = []
    loader.loaded.connect(lambda name, _image: got.append(name))
    loader.failed.connect(lambda name, _error: got.append(name))
    for i in range(40):
        make_image(tmp_path / f"{i}.png", (300, 200))
        loader.request(f"{i}.png", str(tmp_path / f"{i}.png"))
    assert loader.shutdown(5000)  # waits for the running decodes, drops the queued ones
    assert loader.pool.activeThreadCount() == 0
    qtbot.wait(50)  # results posted before the end are delivered now, and ignored
    assert got == [] and loader.cache == {} and loader.in_flight == set()
    loader.request("0.png", str(tmp_path / "0.png"))  # refused after shutdown
    assert loader.pool.activeThreadCount() == 0 and loader.in_flight == set()
    assert loader.shutdown()  # idempotent


def test_closing_the_window_shuts_the_loader_down(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.close()
    assert window.loader.closed and window.loader.pool.activeThreadCount() == 0


def test_a_file_that_fails_to_decode_is_marked_unreadable(make_window, tmp_path, qtbot):
    folder = tmp_path / "img"
    make_image(folder / "a.png")
    good = (folder / "a.png").read_bytes()
    (folder / "b.png").write_bytes(good[:60])  # a valid header, then nothing
    window = make_window(folder)
    window.open_image("b.png")
    qtbot.waitUntil(lambda: window.files_panel.model.infos["b.png"].status == Status.UNREADABLE)
