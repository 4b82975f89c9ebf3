"""Kept versions made durable without an fsync on the save's critical path.

A version a writer records after its rename (``history_store.record_written``) is a second
copy of bytes the annotation file already holds, so it may reach the disk a little later: one
worker thread fsyncs it and its folder. It becomes the only copy when the next save replaces
the file; before that rename ``make_durable`` waits for the worker (or fsyncs the version
itself when another process wrote it recently and its fsync is not known here). So a power cut
or a kill never loses the version a save replaced, and a save pays for one file fsync and one
folder fsync, the same as any durable write.
"""

from __future__ import annotations

import logging
import os
import threading
import time
from collections import OrderedDict
from concurrent.futures import Future, ThreadPoolExecutor

from .atomic import fsync_dir

YOUNG_S = 60.0  # a file older than this was written back by the kernel (dirty expiry: 30 s)
_KNOWN = 4096  # synced paths remembered (the newest versions of the files a session saves)
_log = logging.getLogger(__name__)
_lock = threading.Lock()
_pool: ThreadPoolExecutor | None = None
_pending: dict[str, Future[None]] = {}
_synced: OrderedDict[str, None] = OrderedDict()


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
    global _pool
    future: Future[None] | None
    with _lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="history-sync")
        try:
            future = _pool.submit(_sync, path, list(dirs))
        except RuntimeError:  # the interpreter is shutting down: no new threads
            future = None
        else:
            _pending[path] = future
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
    """Wait for every pending fsync (tests; a process about to exit on purpose)."""
    with _lock:
        futures = list(_pending.values())
    for future in futures:
        try:
            future.result()
        except OSError:
            pass


def _after_fork() -> None:
    """A forked child has no worker thread: its futures would never finish."""
    global _pool, _lock
    _pool = None
    _lock = threading.Lock()
    _pending.clear()
    _synced.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_after_fork)
