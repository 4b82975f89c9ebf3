"""First pixels fast: a reduced (DCT-scaled) preview, then the full image; prefetch order."""

import threading

import pytest
from PIL import Image
from PyQt5.QtCore import QRunnable, QSize
from PyQt5.QtGui import QImage

from labelimg_rel.gui import image_loader
from labelimg_rel.gui.image_loader import ImageLoader, header_size, preview_size, view_target
from tests.conftest import make_image


@pytest.fixture(params=["turbo", "qt"])
def decoder(request, monkeypatch):
    """Both decoders: libjpeg-turbo through simplejpeg when installed, and Qt's fallback."""
    if request.param == "qt":
        monkeypatch.setattr(image_loader, "simplejpeg", None)
    elif image_loader.simplejpeg is None:
        pytest.skip("simplejpeg is not installed")
    return request.param


def photo(path, size=(1600, 1000)) -> str:
    """A JPEG big enough to get a preview (a gradient: any content will do)."""
    w, h = size
    img = Image.linear_gradient("L").resize((w, h)).convert("RGB")
    img.save(path, quality=90)
    return str(path)


def collect(loader: ImageLoader) -> list:
    got = []
    loader.ready.connect(lambda name, image, full: got.append((name, image.size(), full)))
    return got


def test_a_preview_at_the_requested_size_then_the_full_image(tmp_path, qtbot, loader, decoder):
    loader = loader()
    got = collect(loader)
    previews = []
    loader.preview_loaded.connect(lambda name, image: previews.append(image.size()))
    path = photo(tmp_path / "a.jpg")
    with qtbot.waitSignal(loader.loaded, timeout=10_000):
        loader.request("a.jpg", path, target=QSize(700, 440))  # shown at 0.44: a half will do
    assert got == [("a.jpg", QSize(800, 500), False), ("a.jpg", QSize(1600, 1000), True)]
    assert previews == [QSize(800, 500)]
    assert list(loader.cache) == ["a.jpg"]  # only the full image is kept
    assert loader.cache["a.jpg"].size() == QSize(1600, 1000)


def test_a_preview_comes_at_the_coarsest_reduction_that_still_fills_the_view():
    full = QSize(1920, 1080)
    assert preview_size(full, QSize(1207, 679)) == QSize(960, 540)  # 0.63: the half
    assert preview_size(full, QSize(400, 225)) == QSize(480, 270)  # a quarter
    assert preview_size(full, QSize(100, 56)) == QSize(240, 135)  # at most an eighth
    assert preview_size(full, QSize(1920, 1080)) is None  # full size is needed
    assert preview_size(full, None) is None
    assert preview_size(QSize(640, 480), QSize(100, 75)) is None  # small: decodes fast anyway
    assert view_target(full, 0.5) == QSize(960, 540)


def test_zoomed_in_the_full_image_comes_without_a_preview(tmp_path, qtbot, loader):
    loader = loader()
    got = collect(loader)
    with qtbot.waitSignal(loader.loaded, timeout=10_000):
        loader.request("a.jpg", photo(tmp_path / "a.jpg"), target=QSize(3200, 2000))
    assert got == [("a.jpg", QSize(1600, 1000), True)]


def test_a_png_requested_with_a_target_still_shows(tmp_path, qtbot, loader):
    """PNG has no reduced decode: the full image comes straight away, nothing is lost."""
    loader = loader()
    got = collect(loader)
    make_image(tmp_path / "a.png", (1600, 1000))
    with qtbot.waitSignal(loader.loaded, timeout=10_000):
        loader.request("a.png", str(tmp_path / "a.png"), target=QSize(700, 440))
    assert got == [("a.png", QSize(1600, 1000), True)]


def test_previews_can_be_switched_off(tmp_path, qtbot, loader):
    loader = loader()
    loader.previews = False
    got = collect(loader)
    with qtbot.waitSignal(loader.loaded, timeout=10_000):
        loader.request("a.jpg", photo(tmp_path / "a.jpg"), target=QSize(700, 440))
    assert got == [("a.jpg", QSize(1600, 1000), True)]


def test_a_broken_jpeg_fails_once_with_a_target(tmp_path, qtbot, loader, decoder):
    loader = loader()
    good = (tmp_path / "good.jpg")
    photo(good)
    (tmp_path / "bad.jpg").write_bytes(good.read_bytes()[:400])  # the header, no scan data
    failed = []
    loader.failed.connect(lambda name, error: failed.append(name))
    loader.request("bad.jpg", str(tmp_path / "bad.jpg"), target=QSize(700, 440))
    qtbot.waitUntil(lambda: loader.in_flight == set(), timeout=10_000)
    loader.settle()
    # A truncated JPEG may decode grey-filled (Qt) or fail (turbo, then Qt): never both, no crash.
    assert failed in ([], ["bad.jpg"])
    assert ("bad.jpg" in loader.cache) != bool(failed)


def test_an_exif_rotated_jpeg_reports_its_shown_size(tmp_path, qtbot, loader):
    path = tmp_path / "rot.jpg"
    exif = Image.Exif()
    exif[0x0112] = 6  # rotate 90 degrees on display
    Image.linear_gradient("L").resize((1600, 1000)).convert("RGB").save(path, exif=exif.tobytes())
    assert header_size(str(path)) == QSize(1000, 1600)
    loader = loader()
    got = collect(loader)
    with qtbot.waitSignal(loader.loaded, timeout=10_000):
        loader.request("rot.jpg", str(path), target=QSize(440, 700))
    assert got == [("rot.jpg", QSize(500, 800), False), ("rot.jpg", QSize(1000, 1600), True)]


def test_prefetch_follows_the_given_order_and_drops_what_was_passed(tmp_path, qtbot, loader):
    loader = loader()
    paths = {f"{i}.png": str(make_image(tmp_path / f"{i}.png", (64, 48))) for i in range(6)}
    loader.pool.setMaxThreadCount(1)
    busy, release = threading.Event(), threading.Event()
    loader.pool.start(_Blocker(busy, release))  # the one worker is busy: nothing starts yet
    assert busy.wait(10)
    loader.prefetch([(n, paths[n]) for n in ("1.png", "2.png", "0.png")])
    loader.prefetch([(n, paths[n]) for n in ("4.png", "5.png", "3.png")])  # the key went on
    release.set()
    loader.settle()
    loader.settle()
    assert {"4.png", "5.png", "3.png"} <= set(loader.cache)
    assert not set(loader.cache) & {"1.png", "2.png", "0.png"}  # passed before they started
    assert loader.in_flight == set()


class _Blocker(QRunnable):
    """Holds the pool's only thread until released (a decode queue that is not drained yet,
    whatever the machine's load)."""

    def __init__(self, busy: threading.Event, release: threading.Event) -> None:
        super().__init__()
        self.busy, self.release = busy, release

    def run(self) -> None:
        self.busy.set()
        self.release.wait(10)


def test_prefetches_wait_for_the_shown_images_first_pixels(tmp_path, qtbot, loader):
    loader = loader()
    order = []
    loader.ready.connect(lambda name, _image, full: order.append((name, full)))
    shown = photo(tmp_path / "shown.jpg")
    other = photo(tmp_path / "next.jpg")
    loader.request("shown.jpg", shown, target=QSize(700, 440))
    loader.prefetch([("next.jpg", other)])
    assert loader.in_flight == {"shown.jpg"}  # the prefetch is held back ...
    qtbot.waitUntil(lambda: len(order) == 3, timeout=10_000)
    assert order[0] == ("shown.jpg", False)  # ... until the preview is there
    assert set(order[1:]) == {("shown.jpg", True), ("next.jpg", True)}


def test_a_new_jump_drops_the_previous_ones(tmp_path, qtbot, loader):
    loader = loader()
    loader.pool.setMaxThreadCount(1)
    got = collect(loader)
    paths = [photo(tmp_path / f"{i}.jpg") for i in range(4)]
    loader.request("0.jpg", paths[0], target=QSize(700, 440))
    # The one worker is held after 0.jpg (if it started it) so 1 and 2 are still queued when
    # the next jumps come, whatever the machine's load: the loader's own race (a queued decode
    # the worker took just before its cancel) is a decode too many, not what this checks.
    busy, release = threading.Event(), threading.Event()
    loader.pool.start(_Blocker(busy, release), image_loader._PRIORITY_SHOW + 1)  # next to run
    for i, path in enumerate(paths[1:], start=1):
        loader.request(f"{i}.jpg", path, target=QSize(700, 440))
    release.set()
    qtbot.waitUntil(lambda: ("3.jpg", QSize(1600, 1000), True) in got, timeout=10_000)
    loader.settle()
    assert not any(name in ("1.jpg", "2.jpg") for name, _size, _full in got)  # never started
    assert loader.in_flight == set()


def test_shutdown_during_previews_is_clean(tmp_path, qtbot, loader):
    loader = loader()
    got = []
    loader.ready.connect(lambda name, _image, _full: got.append(name))
    loader.failed.connect(lambda name, _error: got.append(name))
    for i in range(12):
        path = photo(tmp_path / f"{i}.jpg")
        loader.request(f"{i}.jpg", path, target=QSize(700, 440))
        loader.prefetch([(f"p{i}", path)])
    assert loader.shutdown(10_000)
    assert loader.pool.activeThreadCount() == 0
    qtbot.wait(50)  # results posted before the end arrive now, and are ignored
    assert got == [] and loader.cache == {} and loader.in_flight == set()
    loader.request("0.jpg", str(tmp_path / "0.jpg"), target=QSize(700, 440))
    loader.prefetch([("1.jpg", str(tmp_path / "1.jpg"))])
    assert loader.in_flight == set() and loader.shutdown()


def test_the_cache_budget_holds_with_previews(tmp_path, qtbot, loader):
    one = QImage(1600, 1000, QImage.Format_RGB32).sizeInBytes()
    loader = loader(budget_bytes=2 * one)
    for i in range(4):
        path = photo(tmp_path / f"{i}.jpg")
        with qtbot.waitSignal(loader.loaded, timeout=10_000):
            loader.request(f"{i}.jpg", path, target=QSize(700, 440))
        loader.settle()
    assert list(loader.cache) == ["2.jpg", "3.jpg"]
    assert loader.cache_bytes() <= 2 * one


def test_a_prefetch_at_a_zoom_keeps_big_frames_scaled_to_it(tmp_path, qtbot, loader):
    loader = loader()
    big, small = photo(tmp_path / "big.jpg", (1920, 1080)), photo(tmp_path / "s.jpg", (640, 480))
    loader.prefetch([("big.jpg", big), ("s.jpg", small)], 0.5)
    loader.settle()
    assert loader.scaled_for("big.jpg", 0.5).size() == QSize(960, 540)
    assert loader.scaled_for("big.jpg", 0.6) is None  # another zoom: the full image is drawn
    assert loader.scaled_for("s.jpg", 0.5) is None  # small frames draw fast as they are
    assert loader.cache_bytes() == sum(i.sizeInBytes() for i in loader.cache.values()) \
        + 960 * 540 * 4  # the scaled frame counts against the budget
    loader.clear()
    assert loader.scaled_for("big.jpg", 0.5) is None
