"""Images decoded off the UI thread: a fast preview first, then the full image, with prefetch
and a memory-bounded LRU cache.

QImageReader (or libjpeg-turbo through simplejpeg, when installed) runs in a QThreadPool worker;
the finished QImage comes back to the GUI thread through a queued signal (QPixmap must be made
there). The cache holds full images up to a byte budget, so prefetching the neighbours makes A/D
instant without growing memory unbounded.

First pixels: a jump (file list, N, a filter) cannot be prefetched. ``request(..., target=)``
with the size the view shows the image at decodes a JPEG first at a power-of-two reduction in
the DCT (1/2 .. 1/8: the decoder skips most of the inverse DCT and colour work), sends it as
``preview_loaded``, then decodes the full image in the same task (``loaded``). The window
stretches the preview over the image rect, so boxes and arrows never move when it is replaced.
Previews are never cached: they live for a few tens of milliseconds. Other formats have no
cheap reduced decode, so they get the full decode only.

The full decode starts in the worker straight after the preview: the sharp frame used to wait
for the preview's paint, and came 3x later than LabelImg's (which decodes the full image at
once). With ``hold=True`` the caller promises ``frame_shown(name)`` once the preview is painted:
until then (or until the full image is in) the prefetches wait, so on two cores the first
frame is painted while only its own full decode competes with the GUI thread for the CPU.

A held key (``request(..., held=True)``: the window's D or A is an auto-repeat) is different:
the next key comes before a full decode could be looked at, so its frames get their previews
only, and the full decode of the last one starts once no request came for QUIET_MS (the key
was let go). A full decode per passed frame took a core from the GUI thread for images nobody
saw.

Stepping onto a prefetched frame: ``prefetch(..., scale=)`` (the view's zoom) also keeps big
frames scaled to that zoom (``scaled_for``), so the canvas blits a ready frame instead of
smooth-scaling two megapixels on the GUI thread (~6 ms of a D); cached frames are scaled again
when the zoom changed. ``run_ahead`` runs other small prefetch work (the neighbours'
annotation parse) on the same pool.

Lifetime: a worker needs the GIL to run and to emit, and the pool's destructor waits for its
workers without releasing the GIL, so destroying a busy pool deadlocks. ``shutdown`` therefore
drops the queue and waits with the GIL released before anyone may destroy the loader; results
that still arrive afterwards are ignored.
"""

from __future__ import annotations

import itertools
import sys
from collections import OrderedDict
from collections.abc import Callable, Iterable

from PyQt5.QtCore import (
    QBuffer,
    QByteArray,
    QCoreApplication,
    QIODevice,
    QObject,
    QRunnable,
    QSize,
    Qt,
    QThreadPool,
    QTimer,
    pyqtSignal,
)
from PyQt5.QtGui import QImage, QImageIOHandler, QImageReader

from .frame_sizes import (  # noqa: F401  (preview_size, view_target: the loader's API too)
    SCALE_TOLERANCE,
    prescaled_size,
    preview_size,
    view_target,
)

try:  # optional: libjpeg-turbo's decoder, about 25 % faster than Qt's on reduced decodes
    import simplejpeg
except ImportError:  # pragma: no cover - depends on the environment
    simplejpeg = None

DEFAULT_BUDGET = 128 * 2 ** 20  # about 15 decoded 1920x1080 frames
_PRIORITY_SHOW, _PRIORITY_PREFETCH = 100, 50
# A worker needs the GIL to start, and again after each file read and decode. While the GUI
# thread runs Python (building the scene of the image being decoded) CPython hands the GIL
# over only every switch interval, 5 ms by default: a preview would start late and wait again
# twice. A shorter interval costs the threads a little throughput for that latency.
SWITCH_INTERVAL_S = 0.0005
QUIET_MS = 50  # no request for this long (auto-repeat: every 30-40 ms): the key was let go
def _oriented(reader: QImageReader, size: QSize) -> QSize:
    """Qt reports the stored size; an EXIF rotation by 90 degrees swaps the shown one."""
    if int(reader.transformation()) & int(QImageIOHandler.TransformationRotate90):
        return QSize(size.height(), size.width())
    return size


def open_reader(path: str) -> QImageReader:
    """Qt's reader on ``path``. A name that is not valid UTF-8 (Python keeps its bytes as lone
    surrogates, which a QString cannot carry) is read by Python into a buffer the reader
    keeps, so such an image shows instead of being "unreadable"."""
    try:
        path.encode("utf-8")
    except UnicodeEncodeError:
        try:
            with open(path, "rb") as fh:
                data = fh.read()
        except OSError:
            return QImageReader(path)  # it says why it cannot read
        buffer = QBuffer()
        buffer.setData(QByteArray(data))
        buffer.open(QIODevice.OpenModeFlag.ReadOnly)
        reader = QImageReader(buffer)
        reader.keep_alive = buffer  # the device must outlive the reader
        return reader
    return QImageReader(path)


def header_size(path: str) -> QSize:
    """Pixel size as shown (EXIF rotation applied) from the file header only (no decoding);
    invalid when unreadable."""
    reader = open_reader(path)
    reader.setAutoTransform(True)
    size = reader.size()
    return _oriented(reader, size) if size.isValid() and reader.canRead() else QSize()


class _Relay(QObject):
    # name, image (null on failure), error, is_full, task token, pre-scaled image, its scale
    done = pyqtSignal(str, QImage, str, bool, int, QImage, float)
    # name, the cache key of the frame scaled, the scaled frame, its scale
    rescaled = pyqtSignal(str, "qint64", QImage, float)


def _turbo(path: str, reader: QImageReader, scaled: QSize | None) -> QImage | None:
    """libjpeg-turbo's decode of a plain (unrotated) JPEG, or None to let Qt do it. The full
    decode uses the accurate DCT and upsampling (the same pixels as Qt's), a preview the fast
    ones."""
    if simplejpeg is None or bytes(reader.format()) != b"jpeg" \
            or reader.transformation() != QImageIOHandler.TransformationNone:
        return None
    try:
        with open(path, "rb") as fh:
            data = fh.read()
        if scaled is None:
            array = simplejpeg.decode_jpeg(data, colorspace="BGRA")
        else:
            array = simplejpeg.decode_jpeg(data, colorspace="BGRA", fastdct=True,
                                           fastupsample=True, min_width=scaled.width(),
                                           min_height=scaled.height())
    except (OSError, ValueError):  # CMYK, truncated, unusual: Qt decides (and reports)
        return None
    height, width = array.shape[:2]
    # BGRA bytes are Format_RGB32 on little-endian; copy so the image owns its pixels.
    return QImage(array.data, width, height, array.strides[0], QImage.Format_RGB32).copy()


class _Decode(QRunnable):
    """One image: optionally a preview for ``target``, then at once the full decode.
    ``cancelled`` is set from the GUI thread for work nobody waits for any more; a race only
    means one decode too many, whose result is recognised by its token."""

    def __init__(self, name: str, path: str, relay: _Relay, token: int, shown: bool,
                 target: QSize | None = None, hold: bool = False,
                 scale: float | None = None) -> None:
        super().__init__()
        self.name, self.path, self.relay, self.token, self.target = name, path, relay, token, target
        self.scale = scale  # a prefetch's: also scale the full image to this zoom
        self.shown = shown  # asked for by the view, not a prefetch
        self.hold = hold  # after a preview, prefetches wait for frame_shown()
        self.stepping = False  # a held key's: a preview only (the full decode comes later)
        self.cancelled = False
        self.started = False

    def run(self) -> None:
        if self.cancelled:
            return
        self.started = True
        if self.target is not None:
            if self._preview() and self.stepping:
                return  # the loader decodes it in full if it is still shown at the key's end
            if self.cancelled:  # the user has moved on: no full image nobody looks at
                return
        self._full()

    def _full(self) -> None:
        reader = open_reader(self.path)
        reader.setAutoTransform(True)
        image = _turbo(self.path, reader, None)
        if image is None:
            image = reader.read()
        error = "" if not image.isNull() else reader.errorString()
        small, scale = QImage(), 0.0
        size = prescaled_size(image.size(), self.scale) if not image.isNull() else None
        if size is not None and self.scale is not None and not self.cancelled:
            small = image.scaled(size, Qt.AspectRatioMode.IgnoreAspectRatio,
                                 Qt.TransformationMode.SmoothTransformation)
            scale = self.scale
        self.relay.done.emit(self.name, image, error, True, self.token, small, scale)

    def _preview(self) -> bool:
        """Send a reduced decode, if the format has a cheap one; True if sent."""
        reader = open_reader(self.path)
        reader.setAutoTransform(True)
        if bytes(reader.format()) != b"jpeg":
            return False
        shown = preview_size(_oriented(reader, reader.size()), self.target)
        if shown is None:
            return False
        size = _oriented(reader, shown)  # back to the stored orientation, which is decoded
        image = _turbo(self.path, reader, size)
        if image is None:
            reader.setQuality(0)  # Qt's fast DCT and upsampling, like the turbo preview
            reader.setScaledSize(size)
            image = reader.read()
        if image.isNull():  # a broken file is reported by the full decode
            return False
        self.relay.done.emit(self.name, image, "", False, self.token, QImage(), 0.0)
        return True


class _Call(QRunnable):
    """A small job for the decoders' pool (reading a neighbour's annotation ahead)."""

    def __init__(self, job: Callable[[], None]) -> None:
        super().__init__()
        self.job = job

    def run(self) -> None:
        self.job()


class ImageLoader(QObject):
    loaded = pyqtSignal(str, QImage)  # the full image (also cached)
    preview_loaded = pyqtSignal(str, QImage)  # a reduced first image; the full one follows
    ready = pyqtSignal(str, QImage, bool)  # either of the above: name, image, is_full
    failed = pyqtSignal(str, str)

    def __init__(self, parent: QObject | None = None, budget_bytes: int = DEFAULT_BUDGET) -> None:
        super().__init__(parent)
        self.budget = budget_bytes
        self.cache: OrderedDict[str, QImage] = OrderedDict()
        self.scaled: dict[str, tuple[float, QImage]] = {}  # prefetched frames at a zoom
        self.previews = True  # False: full decodes only (benchmarks, comparisons)
        self._tasks: dict[str, _Decode] = {}
        self._tokens = itertools.count(1)
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(2)
        self._relay = _Relay(self)
        self._relay.done.connect(self._done)
        self._relay.rescaled.connect(self._rescaled)
        # Prefetches wait while an on-screen image has no pixels yet: on two cores its decode
        # then has one to itself and the GUI thread the other.
        self._awaiting: set[str] = set()
        self._deferred: list[tuple[str, str]] = []
        self._held = False  # a held key's requests are coming
        self._prefetch_scale: float | None = None  # the view's zoom the prefetches scale to
        self._sharp_later: tuple[str, str] | None = None  # its last frame, shown as a preview
        self._quiet = QTimer(self)  # a held key let go: the last frame's full decode may run
        self._quiet.setSingleShot(True)
        self._quiet.timeout.connect(self._key_let_go)
        self.closed = False
        if sys.getswitchinterval() > SWITCH_INTERVAL_S:
            sys.setswitchinterval(SWITCH_INTERVAL_S)

    @property
    def in_flight(self) -> set[str]:
        """Names whose full image is queued or being decoded."""
        return set(self._tasks)

    def cached(self, name: str) -> QImage | None:
        image = self.cache.get(name)
        if image is not None:
            self.cache.move_to_end(name)
        return image

    def scaled_for(self, name: str, scale: float) -> QImage | None:
        """The cached frame of ``name`` scaled for a view at ``scale`` device pixels per image
        pixel (made by the prefetch off the GUI thread), or None."""
        entry = self.scaled.get(name)
        if entry is None or name not in self.cache \
                or abs(entry[0] - scale) > SCALE_TOLERANCE * max(1.0, scale):
            return None
        return entry[1]

    def request(self, name: str, path: str, target: QSize | None = None,
                hold: bool = False, held: bool = False) -> None:
        """Decode ``name`` (the full image arrives as ``loaded``). With ``target``, the size
        the view shows it at, this is the image on screen: it goes before prefetches, a JPEG
        big enough sends a reduced ``preview_loaded`` first, prefetches wait for its first
        pixels, and earlier on-screen requests are dropped (the user has moved on; one being
        decoded stops after its preview). ``hold``: after a preview, the prefetches also wait
        for ``frame_shown(name)`` or the full image. ``held``: a held key's, whose full decode
        waits until no request came for QUIET_MS."""
        if self.closed or name in self.cache:
            return
        shown = target is not None
        if shown:
            self._sharp_later = None
        if not self.previews:
            target = None
        task = self._tasks.get(name)
        if shown:  # earlier on-screen images: the user has moved on
            self._awaiting.add(name)  # first, so dropping them releases no prefetch
            for other, queued in list(self._tasks.items()):
                if other != name and queued.shown:
                    self._cancel(other)
        if task is not None:
            if not shown or task.shown or task.started:
                return  # already coming (a running decode is not restarted for a preview)
            self._cancel(name, release=False)  # a queued prefetch: replaced by this request
        self._start(name, path, shown, target, hold=shown and hold and target is not None)
        if shown and held and target is not None:
            self._tasks[name].stepping = self._held = True
            self._quiet.start(QUIET_MS)

    def _key_let_go(self) -> None:
        """No held key's request for QUIET_MS: the last frame it showed gets its full decode."""
        self._held = False
        later, self._sharp_later = self._sharp_later, None
        if later is not None and later[0] not in self.cache and later[0] not in self._tasks:
            self._start(*later, True, None)

    def showing(self, name: str) -> None:
        """``name`` is on screen from the cache: the decodes of images shown before it are
        for frames the user has passed (a held key's last one would go on to its full
        decode once the key is let go)."""
        for other, task in list(self._tasks.items()):
            if other != name and task.shown:
                self._cancel(other)
        if self._sharp_later is not None and self._sharp_later[0] != name:
            self._sharp_later = None

    def frame_shown(self, name: str) -> None:
        """The preview of ``name`` is painted: the prefetches may start."""
        self._first_pixels(name)

    def prefetch(self, items: Iterable[tuple[str, str]], scale: float | None = None) -> None:
        """Decode these ``(name, path)`` pairs into the cache, most wanted first (the window
        puts the stepping direction first). Queued prefetches not in ``items`` are dropped,
        so a held key never leaves a backlog of frames it has passed. ``scale``: the view's
        device pixels per image pixel now; big frames are also kept scaled to it
        (``scaled_for``), so their first paint is a blit."""
        if self.closed:
            return
        self._prefetch_scale = scale
        items = list(items)
        wanted = {name for name, _ in items}
        for name, task in list(self._tasks.items()):
            if not task.shown and not task.started and name not in wanted:
                self._cancel(name)
        if self._awaiting:
            self._deferred = items
            return
        self._deferred = []
        for rank, (name, path) in enumerate(items):
            if name not in self.cache and name not in self._tasks:
                self._start(name, path, False, None, rank, scale=scale)
            elif name in self.cache and scale is not None \
                    and self.scaled_for(name, scale) is None:
                self._rescale(name, self.cache[name], scale)

    def _rescale(self, name: str, image: QImage, scale: float) -> None:
        """Scale a cached frame to a new zoom (the window was resized, the fit changed), off
        the GUI thread; kept only if that frame is still the cached one."""
        size = prescaled_size(image.size(), scale)
        if size is None:
            return

        key, relay = image.cacheKey(), self._relay

        def job() -> None:
            relay.rescaled.emit(name, key, image.scaled(
                size, Qt.AspectRatioMode.IgnoreAspectRatio,
                Qt.TransformationMode.SmoothTransformation), scale)

        self.run_ahead(job)

    def _rescaled(self, name: str, key: int, small: QImage, scale: float) -> None:
        """A rescale's result, kept if its frame is still the one cached (GUI thread)."""
        image = self.cache.get(name)
        if image is not None and image.cacheKey() == key and not self.closed:
            self.scaled[name] = (scale, small)

    def run_ahead(self, job: Callable[[], None]) -> None:
        """Run ``job`` (thread-safe, Qt-free) on the pool, before the queued prefetches
        (it takes a millisecond; a decode tens); ``settle`` waits for it too."""
        if not self.closed:
            self.pool.start(_Call(job), _PRIORITY_PREFETCH + 1)

    def _first_pixels(self, name: str) -> None:
        """``name`` is on screen (or gone): start the prefetches that waited for it."""
        self._awaiting.discard(name)
        if not self._awaiting and self._deferred:
            self.prefetch(self._deferred, self._prefetch_scale)

    def _start(self, name: str, path: str, shown: bool, target: QSize | None,
               rank: int = 0, hold: bool = False, scale: float | None = None) -> None:
        task = _Decode(name, path, self._relay, next(self._tokens), shown, target, hold, scale)
        self._tasks[name] = task
        if shown:
            self._awaiting.add(name)
        self.pool.start(task, _PRIORITY_SHOW if shown else _PRIORITY_PREFETCH - min(rank, 40))

    def _cancel(self, name: str, release: bool = True) -> None:
        task = self._tasks.pop(name, None)
        if task is not None:
            task.cancelled = True  # a worker between its preview and full decode stops there
        if release:
            self._first_pixels(name)

    def clear(self) -> None:
        self.cache.clear()
        self.scaled.clear()

    def wait(self, msecs: int = 10_000) -> bool:
        """Wait for the workers (their results are still queued for the GUI thread); a held
        key's full decode goes ahead (its timer cannot fire while this blocks)."""
        self._key_let_go()
        return self.pool.waitForDone(msecs)

    def shutdown(self, msecs: int = 30_000) -> bool:
        """Stop for good before the loader is destroyed: no new requests, the queue dropped,
        running workers awaited with the GIL released (so they can finish emitting). Later
        results are ignored. Idempotent; False if a worker was still running after ``msecs``."""
        self.closed = True
        self._quiet.stop()
        self._sharp_later = None
        for task in self._tasks.values():
            task.cancelled = True  # a worker between preview and full decode stops there
        self._tasks.clear()
        self._awaiting.clear()
        self._deferred = []
        self.pool.clear()
        done = self.pool.waitForDone(msecs)
        self.clear()
        return done

    def settle(self, msecs: int = 10_000) -> None:
        """Wait until nothing is queued, decoding or undelivered (tests, tools, benchmarks):
        delivering a result may start more work (held prefetches), so wait again after it."""
        QCoreApplication.processEvents()  # a frame_shown() already queued starts the prefetches
        for _ in range(100):
            self.wait(msecs)
            QCoreApplication.processEvents()
            if not self._tasks and self.pool.activeThreadCount() == 0:
                return

    def cache_bytes(self) -> int:
        return sum(img.sizeInBytes() for img in self.cache.values()) \
            + sum(img.sizeInBytes() for _scale, img in self.scaled.values())

    def _done(self, name: str, image: QImage, error: str, is_full: bool, token: int,
              small: QImage, scale: float) -> None:
        if self.closed or name in self.cache:  # late, or a duplicate of a decode that won
            return
        if not is_full:
            self.preview_loaded.emit(name, image)
            self.ready.emit(name, image, False)
            task = self._tasks.get(name)
            if task is not None and task.token == token and task.stepping:
                del self._tasks[name]  # a held key's preview: all the task does
                self._sharp_later = (name, task.path)
                if not self._held:  # the key was let go before it came
                    self._key_let_go()
            if task is None or task.token != token or not task.hold:
                self._first_pixels(name)  # else at frame_shown(), or with the full image
            return
        task = self._tasks.get(name)
        if task is not None and task.token == token:
            del self._tasks[name]
        if image.isNull():
            if task is not None and task.token == token:
                self.failed.emit(name, error or "unknown decoding error")
                self._first_pixels(name)
            return
        self.cache[name] = image
        self.cache.move_to_end(name)
        if not small.isNull():
            self.scaled[name] = (scale, small)
        else:
            self.scaled.pop(name, None)  # one made from an earlier decode is not this one's
        while len(self.cache) > 1 and self.cache_bytes() > self.budget:
            self.scaled.pop(self.cache.popitem(last=False)[0], None)
        self.loaded.emit(name, image)
        self.ready.emit(name, image, True)
        self._first_pixels(name)
