"""What a save makes durable after it returns, on one worker thread, and what it must not.

A save waits for its new file's fsync and the rename (atomic: the file is whole, old or new,
whatever happens). Two fsyncs follow on the worker, not on the save's path:

- the folder's, which makes the rename itself survive a power cut (``folder_later``; a kill
  does not undo a rename, and the worker runs within milliseconds: a power cut in between
  finds the previous version whole, as one just before the save would);
- the new version's copy in the history (``sync_later``): a second copy of bytes the file
  already holds. It becomes the only copy when the next save replaces the file, so before
  that rename ``make_durable`` waits for the worker (or fsyncs the copy itself when another
  process wrote it recently and its fsync is not known here). The version a save replaces is
  never lost, to a kill or a power cut.

A process exits only after the worker is done (the executor joins at exit).
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections import OrderedDict
from concurrent.futures import Future, ThreadPoolExecutor

from .atomic import fsync_dir

WORKER_NICE = 10  # the worker thread's nice value (Linux: per thread)
YOUNG_S = 60.0  # a file older than this was written back by the kernel (dirty expiry: 30 s)
_KNOWN = 4096  # synced paths remembered (the newest versions of the files a session saves)
_log = logging.getLogger(__name__)
_lock = threading.RLock()  # re-entrant: a done callback may run in the submitting thread
_pool: ThreadPoolExecutor | None = None
_pending: dict[str, Future[None]] = {}
_synced: OrderedDict[str, None] = OrderedDict()
_folders: set[str] = set()  # folder fsyncs queued and not started
_outstanding: set[Future[None]] = set()  # every fsync not finished yet


def _sync(path: str, dirs: list[str]) -> None:
    """fsync the version, then the folders that list it (a failure is logged: the version is
    still in the page cache, and the next save that relies on it syncs it again)."""
    try:
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
    except OSError as exc:
        _log.warning("history: cannot make %s durable: %s", path, exc)
        raise
    for folder in dirs:
        fsync_dir(folder)


def _done(path: str) -> None:
    with _lock:
        _pending.pop(path, None)
        _synced[path] = None
        while len(_synced) > _KNOWN:
            _synced.popitem(last=False)


def sync_now(path: str, dirs: list[str]) -> None:
    """fsync ``path`` and ``dirs`` before returning (a version the next rename relies on)."""
    try:
        _sync(path, dirs)
    except OSError:
        return
    _done(path)


def sync_later(path: str, dirs: list[str]) -> None:
    """fsync ``path`` and ``dirs`` on the worker thread."""
    future: Future[None] | None
    with _lock:
        try:
            future = _pool_now().submit(_sync, path, list(dirs))
        except RuntimeError:  # the interpreter is shutting down: no new threads
            future = None
        else:
            _pending[path] = future
            _track(future)
    if future is None:
        sync_now(path, dirs)
        return

    def finished(f: Future[None]) -> None:
        if f.exception() is None:
            _done(path)
        else:
            with _lock:
                if _pending.get(path) is f:
                    del _pending[path]
    future.add_done_callback(finished)


def _pool_now() -> ThreadPoolExecutor:
    global _pool
    if _pool is None:
        _pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="history-sync",
                                   initializer=_lower_priority)
    return _pool


def _lower_priority() -> None:
    """The worker runs niced: woken by a save, it does not take the CPU from the thread that
    woke it (on a busy machine that cost the save a scheduler slice)."""
    try:
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(), WORKER_NICE)
    except (AttributeError, OSError):  # not Linux (the whole process would be niced)
        pass


def folder_later(folder: str) -> None:
    """fsync ``folder`` (a save's rename in it) on the worker thread; a request for a folder
    already waiting there is the same request."""
    future: Future[None] | None
    with _lock:
        if folder in _folders:
            return
        try:
            future = _pool_now().submit(_sync_folder, folder)
        except RuntimeError:  # the interpreter is shutting down: no new threads
            future = None
        else:
            _folders.add(folder)
            _track(future)
    if future is None:
        fsync_dir(folder)


def _sync_folder(folder: str) -> None:
    with _lock:
        _folders.discard(folder)
    fsync_dir(folder)


def _track(future: Future[None]) -> None:
    """Count ``future`` as outstanding until it finishes (under ``_lock``)."""
    _outstanding.add(future)

    def gone(f: Future[None]) -> None:
        with _lock:
            _outstanding.discard(f)
    future.add_done_callback(gone)


def make_durable(path: str) -> None:
    """Before a rename makes ``path`` the only copy of some bytes: wait for its pending fsync,
    or fsync it now unless it is known synced or old enough to be on the disk already."""
    with _lock:
        future = _pending.get(path)
        known = path in _synced
    if future is not None:
        try:
            future.result()
            return
        except OSError:
            pass  # synced below
    elif known:
        return
    else:
        try:
            if time.time() - os.stat(path).st_mtime > YOUNG_S:
                return
        except OSError:
            return
    sync_now(path, [os.path.dirname(path)])


def wait_all() -> None:
    """Wait for every pending fsync (tests, benchmarks)."""
    with _lock:
        futures = list(_outstanding)
    for future in futures:
        try:
            future.result()
        except OSError:
            pass


def _after_fork() -> None:
    """A forked child has no worker thread: its futures would never finish."""
    global _pool, _lock
    _pool = None
    _lock = threading.RLock()
    _pending.clear()
    _synced.clear()
    _folders.clear()
    _outstanding.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork)
