"""Images decoded off the UI thread, with prefetch and a memory-bounded LRU cache.

QImageReader runs in a QThreadPool worker; the finished QImage comes back to the GUI thread
through a queued signal (QPixmap must be made there). The cache holds decoded images up to a
byte budget, so prefetching the neighbours makes A/D instant without growing memory unbounded.

Lifetime: a worker needs the GIL to run and to emit, and the pool's destructor waits for its
workers without releasing the GIL, so destroying a busy pool deadlocks. ``shutdown`` therefore
drops the queue and waits with the GIL released before anyone may destroy the loader; results
that still arrive afterwards are ignored.
"""

from __future__ import annotations

from collections import OrderedDict

from PyQt5.QtCore import QCoreApplication, QObject, QRunnable, QSize, QThreadPool, pyqtSignal
from PyQt5.QtGui import QImage, QImageReader

DEFAULT_BUDGET = 128 * 2 ** 20  # about 15 decoded 1920x1080 frames


class _Relay(QObject):
    done = pyqtSignal(str, QImage, str)  # name, image (null on failure), error


class _Decode(QRunnable):
    def __init__(self, name: str, path: str, relay: _Relay) -> None:
        super().__init__()
        self.name, self.path, self.relay = name, path, relay

    def run(self) -> None:
        reader = QImageReader(self.path)
        reader.setAutoTransform(True)
        image = reader.read()
        self.relay.done.emit(self.name, image, "" if not image.isNull() else reader.errorString())


def header_size(path: str) -> QSize:
    """Pixel size from the file header only (no decoding); invalid when unreadable."""
    reader = QImageReader(path)
    reader.setAutoTransform(True)
    size = reader.size()
    return size if size.isValid() and reader.canRead() else QSize()


class ImageLoader(QObject):
    loaded = pyqtSignal(str, QImage)
    failed = pyqtSignal(str, str)

    def __init__(self, parent: QObject | None = None, budget_bytes: int = DEFAULT_BUDGET) -> None:
        super().__init__(parent)
        self.budget = budget_bytes
        self.cache: OrderedDict[str, QImage] = OrderedDict()
        self.in_flight: set[str] = set()
        self.pool = QThreadPool(self)
        self.pool.setMaxThreadCount(2)
        self._relay = _Relay(self)
        self._relay.done.connect(self._done)
        self.closed = False

    def cached(self, name: str) -> QImage | None:
        image = self.cache.get(name)
        if image is not None:
            self.cache.move_to_end(name)
        return image

    def request(self, name: str, path: str) -> None:
        if self.closed or name in self.cache or name in self.in_flight:
            return
        self.in_flight.add(name)
        self.pool.start(_Decode(name, path, self._relay))

    def clear(self) -> None:
        self.cache.clear()

    def wait(self, msecs: int = 10_000) -> bool:
        """Wait for the workers (their results are still queued for the GUI thread)."""
        return self.pool.waitForDone(msecs)

    def shutdown(self, msecs: int = 30_000) -> bool:
        """Stop for good before the loader is destroyed: no new requests, the queue dropped,
        running workers awaited with the GIL released (so they can finish emitting). Later
        results are ignored. Idempotent; False if a worker was still running after ``msecs``."""
        self.closed = True
        self.pool.clear()
        done = self.pool.waitForDone(msecs)
        self.in_flight.clear()
        self.cache.clear()
        return done

    def settle(self, msecs: int = 10_000) -> None:
        """Wait for the workers and deliver their results (tests, tools, benchmarks)."""
        self.wait(msecs)
        QCoreApplication.processEvents()

    def cache_bytes(self) -> int:
        return sum(img.sizeInBytes() for img in self.cache.values())

    def _done(self, name: str, image: QImage, error: str) -> None:
        if self.closed:
            return
        self.in_flight.discard(name)
        if image.isNull():
            self.failed.emit(name, error or "unknown decoding error")
            return
        self.cache[name] = image
        self.cache.move_to_end(name)
        while len(self.cache) > 1 and self.cache_bytes() > self.budget:
            self.cache.popitem(last=False)
        self.loaded.emit(name, image)
