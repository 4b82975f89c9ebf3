"""Where the history lives and how it is written, listed and pruned (see ``history.py``).

Runs under the folder's write lock (``folder_state.folder_lock``), taken by
``locked_write.replace_annotation``, which calls ``keep_replaced`` before its rename and
``record_written`` after it.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from datetime import datetime, timezone

from . import history_sync
from .annotation_bytes import content_counts
from .atomic import atomic_write_text
from .errors import AnnotationFileError
from .folder_state import folder_lock, make_dir_like, state_dir

HISTORY_DIR = "history"
SETTINGS_NAME = "history.json"
SIZE_NAME = ".size"  # the folder history's total bytes, kept up to date under the lock
DEFAULT_VERSIONS = 50
DEFAULT_BYTES = 200 * 1024 * 1024
ENV_VERSIONS, ENV_MB = "LABELIMG_REL_HISTORY_VERSIONS", "LABELIMG_REL_HISTORY_MB"
OUTSIDE = "outside"  # bytes on disk that none of our writers wrote
_TIME = "%Y%m%dT%H%M%S%fZ"
_log = logging.getLogger(__name__)
_NAME = re.compile(r"^(\d+)_(\d{8}T\d{12}Z)_([a-z]+)_b(\d+|-)_r(\d+|-)_([0-9a-f]{12})\.(\w+)$")


@dataclass(frozen=True)
class HistoryLimits:
    max_versions: int = DEFAULT_VERSIONS  # per annotation file; 0: no history
    max_bytes: int = DEFAULT_BYTES  # the folder's whole history


@dataclass(frozen=True)
class Version:
    """One kept version of an annotation file."""

    index: int  # the version's number: restore(path, index)
    time: datetime  # UTC, when it was written (or found, for ``outside``)
    writer: str
    boxes: int | None  # None: the bytes could not be read as an annotation
    relations: int | None
    sha: str  # first 12 hex digits of SHA-256
    path: str  # the kept file
    size: int

    def describe(self) -> str:
        def n(v: int | None) -> str:
            return "?" if v is None else str(v)
        local = self.time.astimezone().strftime("%Y-%m-%d %H:%M:%S")
        return f"#{self.index} {local} {self.writer}: {n(self.boxes)} boxes, " \
               f"{n(self.relations)} relations"


def history_root(folder: str) -> str:
    return os.path.join(state_dir(folder), HISTORY_DIR)


def _split(path: str) -> tuple[str, str, str]:
    """(folder, stem, extension without dot) of an annotation file."""
    path = os.path.abspath(path)
    stem, ext = os.path.splitext(os.path.basename(path))
    return os.path.dirname(path), stem, ext.lstrip(".").lower()


def _stem_dir(path: str) -> str:
    folder, stem, _ = _split(path)
    return os.path.join(history_root(folder), stem)


# ---- limits ----------------------------------------------------------------------------------

def limits_for(folder: str) -> HistoryLimits:
    """The folder's limits: environment, then the folder's history.json, then the defaults."""
    limits = HistoryLimits()
    try:
        with open(os.path.join(state_dir(folder), SETTINGS_NAME), encoding="utf-8") as fh:
            raw = json.load(fh)
        if isinstance(raw, dict):
            versions, mb = raw.get("max_versions"), raw.get("max_mb")
            limits = HistoryLimits(
                versions if isinstance(versions, int) and versions >= 0 else limits.max_versions,
                int(mb * 1024 * 1024) if isinstance(mb, (int, float)) and mb >= 0
                else limits.max_bytes)
    except (OSError, ValueError):
        pass
    env_v, env_mb = os.environ.get(ENV_VERSIONS), os.environ.get(ENV_MB)
    try:
        if env_v:
            limits = HistoryLimits(max(0, int(env_v)), limits.max_bytes)
        if env_mb:
            limits = HistoryLimits(limits.max_versions, max(0, int(float(env_mb) * 1024 * 1024)))
    except ValueError:
        pass  # a malformed variable: the folder's limits stand
    return limits


def set_limits(folder: str, limits: HistoryLimits) -> None:
    """Store the folder's limits (every writer of ours honours them) and prune to them now."""
    if limits.max_versions < 0 or limits.max_bytes < 0:
        raise ValueError("history limits must not be negative")
    make_dir_like(state_dir(folder), folder)
    with folder_lock(folder):
        atomic_write_text(os.path.join(state_dir(folder), SETTINGS_NAME), json.dumps(
            {"max_versions": limits.max_versions,
             "max_mb": round(limits.max_bytes / (1024 * 1024), 3)}) + "\n")
        root = history_root(folder)
        if os.path.isdir(root):
            for stem in os.listdir(root):
                if os.path.isdir(os.path.join(root, stem)):
                    _prune_count(os.path.join(root, stem), limits.max_versions)
            _prune_size(root, limits.max_bytes)


# ---- reading ---------------------------------------------------------------------------------

def _parse_name(folder: str, name: str) -> Version | None:
    m = _NAME.match(name)
    if m is None:
        return None
    try:
        when = datetime.strptime(m.group(2), _TIME).replace(tzinfo=timezone.utc)
        size = os.stat(os.path.join(folder, name)).st_size
    except (ValueError, OSError):
        return None
    boxes, rels = (None if g == "-" else int(g) for g in (m.group(4), m.group(5)))
    return Version(int(m.group(1)), when, m.group(3), boxes, rels, m.group(6),
                   os.path.join(folder, name), size)


def _all_versions(stem_dir: str) -> list[Version]:
    """Every version in a stem's folder (any extension), newest first."""
    try:
        names = os.listdir(stem_dir)
    except OSError:
        return []
    found = [v for v in (_parse_name(stem_dir, n) for n in names) if v is not None]
    return sorted(found, key=lambda v: v.index, reverse=True)


def versions(path: str) -> list[Version]:
    """The kept versions of annotation file ``path``, newest first (its extension only: a.xml
    and a.json of one image have separate histories)."""
    _, _, ext = _split(path)
    return [v for v in _all_versions(_stem_dir(path)) if v.path.lower().endswith("." + ext)]


def version(path: str, index: int) -> Version:
    for v in versions(path):
        if v.index == index:
            return v
    raise AnnotationFileError(path, f"has no kept version #{index} (see `labelimg-rel "
                                    f"history {path}`)")


def read_version(path: str, index: int) -> bytes:
    v = version(path, index)
    try:
        with open(v.path, "rb") as fh:
            return fh.read()
    except OSError as exc:
        raise AnnotationFileError(v.path, f"cannot read: {exc.strerror or exc}") from exc


# ---- writing (under the folder lock, from replace_annotation) --------------------------------

Counts = tuple[int, int] | None


@dataclass(frozen=True)
class _Kept:
    """A kept version as its name says it, without a stat or a date parse (a save lists the
    stem's folder once and needs only the numbers, the extension and the SHA)."""

    index: int
    ext: str  # with its dot, lower case
    sha: str
    name: str


def _kept(stem_dir: str) -> list[_Kept] | None:
    """The stem's kept versions, newest first, read from their names alone; None when the
    stem has no history folder yet."""
    try:
        names = os.listdir(stem_dir)
    except OSError:
        return None
    found = []
    for name in names:
        m = _NAME.match(name)
        if m is not None:
            found.append(_Kept(int(m.group(1)), "." + m.group(7).lower(), m.group(6), name))
    return sorted(found, key=lambda k: k.index, reverse=True)


def _store(path: str, data: bytes, writer: str, counts: Counts | Callable[[], Counts],
           limits: HistoryLimits, sha: str | None = None, before_rename: bool = False,
           also_sync: tuple[str, ...] = ()) -> bool:
    """Keep ``data`` as the stem's next version unless it is the newest already. ``counts`` may
    be a function (parsing is paid only for bytes actually kept); ``sha``: the bytes' SHA-256
    when the caller has it. A version kept ``before_rename`` (the bytes about to be replaced)
    is fsynced now; any other by ``history_sync``'s worker, off the save's path, with the
    folders ``also_sync`` in the same turn of the worker. True when a version was kept."""
    folder, _, ext = _split(path)
    stem_dir = _stem_dir(path)
    listed = _kept(stem_dir)
    existing = listed or []
    mine = [k for k in existing if k.ext == "." + (ext or "txt")]
    sha = (sha or hashlib.sha256(data).hexdigest())[:12]
    if mine and mine[0].sha == sha:
        if before_rename:  # the only copy once the rename is done: on the disk first
            history_sync.make_durable(os.path.join(stem_dir, mine[0].name))
        return False  # already the newest kept version
    root = history_root(folder)
    total = _read_total(root) + len(data)
    created = [] if listed is not None else \
        [d for d in (state_dir(folder), root, stem_dir) if not os.path.isdir(d)]
    if created:  # a stem folder listed just now needs none of them made
        make_dir_like(root, state_dir(folder))
        make_dir_like(stem_dir, root)
    index = existing[0].index + 1 if existing else 1
    when = datetime.now(timezone.utc).strftime(_TIME)
    n = counts() if callable(counts) else counts
    b, r = ("-", "-") if n is None else (str(n[0]), str(n[1]))
    name = f"{index}_{when}_{writer}_b{b}_r{r}_{sha}.{ext or 'txt'}"
    target = os.path.join(stem_dir, name)
    try:
        with open(target, "xb") as fh:  # a new name: nothing to replace, no temp file needed
            fh.write(data)
    except OSError as exc:
        raise AnnotationFileError(target, f"cannot keep the version in the history: "
                                          f"{exc.strerror or exc}") from exc
    # the folders whose entries changed: the stem's, and the parent of each one created
    dirs = [stem_dir] + [os.path.dirname(d) for d in created]
    if before_rename:
        history_sync.sync_now(target, dirs)
    else:
        history_sync.sync_later(target, dirs + list(also_sync))
    keep = max(1, limits.max_versions)
    if len(mine) + 1 > keep:
        total -= _drop(stem_dir, mine[keep - 1:])
    if total > limits.max_bytes:  # down to 90 %: the next full scan is many writes away
        _prune_size(root, limits.max_bytes * 9 // 10)
    else:
        _write_total(root, total)
    return True


def _drop(stem_dir: str, kept: list[_Kept]) -> int:
    """Remove these versions; the bytes freed."""
    freed = 0
    for k in kept:
        target = os.path.join(stem_dir, k.name)
        try:
            freed += os.lstat(target).st_size
        except OSError:
            continue
        _unlink(target)
    return freed


def keep_replaced(path: str, old: bytes, sha: str | None = None,
                  limits: HistoryLimits | None = None) -> None:
    """Keep the bytes a writer is about to replace, unless they are the newest kept version
    (then that version is made durable first: after the rename it is their only copy).
    A history the writer cannot write (a teammate's folder without group write, a full disk)
    does not block the save the user asked for: it is logged as a warning."""
    limits = limits or limits_for(os.path.dirname(os.path.abspath(path)))
    if limits.max_versions <= 0:
        return
    try:
        _store(path, old, OUTSIDE, lambda: content_counts(old, path), limits, sha,
               before_rename=True)
    except (AnnotationFileError, OSError) as exc:
        _log.warning("history: the version %s replaces is not kept: %s", path, exc)


def record_written(path: str, new: bytes, writer: str,
                   counts: tuple[int, int] | None = None, sha: str | None = None,
                   limits: HistoryLimits | None = None, also_sync: tuple[str, ...] = ()
                   ) -> bool:
    """Keep what a writer of ours just wrote (a history that cannot take it is logged; its
    next write keeps these bytes as ``outside``). Runs after the rename: a crash before it
    leaves the previous version kept, these bytes in the file. True when a version was kept
    (its fsync, and the folders ``also_sync``, then follow on the worker)."""
    limits = limits or limits_for(os.path.dirname(os.path.abspath(path)))
    if limits.max_versions <= 0:
        return False
    try:
        return _store(path, new, writer,
                      counts if counts is not None else lambda: content_counts(new, path),
                      limits, sha, also_sync=also_sync)
    except (AnnotationFileError, OSError) as exc:
        _log.warning("history: %s is not kept: %s", path, exc)
        return False


def _prune_count(stem_dir: str, max_versions: int, ext: str | None = None) -> int:
    """Drop the oldest versions beyond ``max_versions`` (per extension; the newest stays);
    returns the bytes freed."""
    freed = 0
    by_ext: dict[str, list[Version]] = {}
    for v in _all_versions(stem_dir):
        by_ext.setdefault(os.path.splitext(v.path)[1].lower(), []).append(v)
    for key, group in by_ext.items():
        if ext is not None and key != "." + ext:
            continue
        for v in group[max(1, max_versions):]:
            _unlink(v.path)
            freed += v.size
    return freed


def _prune_size(root: str, max_bytes: int) -> None:
    """Drop the folder's oldest versions until the history fits ``max_bytes``; each file's
    newest version stays. A scan of the whole history: the writers call it only when the
    running total (``.size``) passes the bound."""
    everything: list[Version] = []
    newest: set[str] = set()
    try:
        stems = os.listdir(root)
    except OSError:
        return
    for stem in stems:
        found = _all_versions(os.path.join(root, stem))
        everything += found
        seen: set[str] = set()
        for v in found:  # newest first
            ext = os.path.splitext(v.path)[1].lower()
            if ext not in seen:
                seen.add(ext)
                newest.add(v.path)
    total = sum(v.size for v in everything)
    for v in sorted(everything, key=lambda v: (v.time, v.index)):
        if total <= max_bytes:
            break
        if v.path in newest:
            continue
        _unlink(v.path)
        total -= v.size
    _write_total(root, total)


def _unlink(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass


def _read_total(root: str) -> int:
    try:
        with open(os.path.join(root, SIZE_NAME), encoding="ascii") as fh:
            return int(fh.read().strip())
    except (OSError, ValueError):
        total = 0
        try:
            for stem in os.listdir(root):
                total += sum(v.size for v in _all_versions(os.path.join(root, stem)))
        except OSError:
            pass
        return total


def _write_total(root: str, total: int) -> None:
    try:
        if not os.path.isdir(root):
            make_dir_like(root, os.path.dirname(root))
        # rewritten in place, never truncated: a file truncated to nothing and written again
        # is flushed to the disk on close by ext4 (auto_da_alloc), a wait on every save
        fd = os.open(os.path.join(root, SIZE_NAME), os.O_WRONLY | os.O_CREAT, 0o666)
        try:
            os.pwrite(fd, f"{total:<20}\n".encode("ascii"), 0)
        finally:
            os.close(fd)
    except (OSError, AnnotationFileError):
        pass  # recounted from the files next time
