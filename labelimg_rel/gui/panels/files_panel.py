"""The files dock: a model/view list of the folder's images with status, filter and progress.

Statuses are read by a worker thread, batch by batch, so a big folder opens at once and the
window stays responsive while every annotation file is parsed. A status the window sets itself
(after a save) is never overwritten by an older reading from the worker.

With a model's predictions loaded, the Order box sorts the list by how much model and labels
disagree (the frame-ranking model the Predictions dock fills); D/A then step in that order.
"""

from __future__ import annotations

import bisect
import multiprocessing
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout
from concurrent.futures.process import BrokenProcessPool

from PyQt5.QtCore import (
    QAbstractListModel,
    QCoreApplication,
    QModelIndex,
    QObject,
    Qt,
    QThread,
    pyqtSignal,
)
from PyQt5.QtGui import QColor
from PyQt5.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QListView,
    QVBoxLayout,
    QWidget,
)

from ...dataset import Dataset, FileInfo, Status, init_worker_process, review_batch
from ...dataset_listing import natural_key
from ...dataset_workers import worker_initargs
from ...model import LabelSet
from ...predictions_rank import FrameRanking
from .rank_sort_proxy import RankSortProxy

PROPAGATED_COLOUR = QColor(190, 120, 0)  # carried by `propagate`, not yet looked at
STATUS_COLOURS = {Status.NONE: QColor(150, 150, 150), Status.ANNOTATED: QColor(40, 110, 220),
                  Status.VERIFIED: QColor(30, 160, 60), Status.UNREADABLE: QColor(210, 40, 40)}
RANK_ROLE = Qt.ItemDataRole.UserRole + 1  # sort key: rank by disagreement, then folder order
ORDERS = ("Folder order", "Most disagreement first")
SCAN_BATCH = 250
PROCESS_THRESHOLD = 2000  # smaller folders are reviewed in the thread (no process start-up)


class _StatusWorker(QObject):
    """Two passes: a bare parse gives every status fast, then the full reading adds the
    review's issue counts (and catches files only the full reader finds unreadable).

    The long second pass runs in a separate process, so it does not hold the GIL the window
    needs for drawing, switching and saving; if no process can be started it runs here."""

    batch = pyqtSignal(int, int, list, bool)  # scan number, first row, FileInfo list, full?

    def __init__(self, dataset: Dataset, names: list[str], labels: LabelSet | None,
                 generation: int) -> None:
        super().__init__()
        self.dataset, self.names, self.labels = dataset, names, labels
        self.generation = generation
        self.stopped = False

    def _chunks(self) -> list[tuple[int, list[str]]]:
        return [(s, self.names[s:s + SCAN_BATCH]) for s in range(0, len(self.names), SCAN_BATCH)]

    def run(self) -> None:
        for start, chunk in self._chunks():
            if self.stopped:
                return
            infos = [self.dataset.quick_info(n) for n in chunk]
            self.batch.emit(self.generation, start, infos, False)
        if len(self.names) > PROCESS_THRESHOLD and self._review_in_process():
            return
        for start, chunk in self._chunks():
            if self.stopped:
                return
            infos = [self.dataset.info(n, self.labels) for n in chunk]
            self.batch.emit(self.generation, start, infos, True)

    def _review_in_process(self) -> bool:
        try:
            pool = ProcessPoolExecutor(
                max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                initializer=init_worker_process,
                initargs=worker_initargs(self.dataset, self.labels))  # its save format too
            jobs = [(start, pool.submit(review_batch, chunk)) for start, chunk in self._chunks()]
            for start, job in jobs:
                while not self.stopped:
                    try:
                        infos = job.result(timeout=0.2)
                        break
                    except FutureTimeout:
                        continue
                if self.stopped:
                    break
                self.batch.emit(self.generation, start, infos, True)
            pool.shutdown(wait=False, cancel_futures=True)
            return True
        except (OSError, BrokenProcessPool):
            return False  # no process could be started: review here instead


class FileListModel(QAbstractListModel):
    progress_changed = pyqtSignal()
    scan_finished = pyqtSignal()

    def __init__(self, labels: LabelSet | None = None, ranking: FrameRanking | None = None
                 ) -> None:
        super().__init__()
        self.labels = labels
        self.ranking = ranking
        self.dataset: Dataset | None = None
        self.names: list[str] = []
        self.infos: dict[str, FileInfo] = {}
        self.unmatched: set[str] = set()
        self._row: dict[str, int] = {}
        self._scan_names: list[str] = []
        self._scanned = 0
        self._reviewed = 0
        self._fresh: set[str] = set()
        self._counts: dict[Status, int] = {s: 0 for s in Status}
        self._thread: QThread | None = None
        self._worker: _StatusWorker | None = None
        self._generation = 0

    def set_dataset(self, dataset: Dataset | None) -> None:
        self.stop_scan()
        self.beginResetModel()
        self.dataset = dataset
        self.names = list(dataset.images) if dataset else []
        self._scan_names = list(self.names)  # the rows the scan reads, by its row numbers
        self._row = {n: i for i, n in enumerate(self.names)}
        self.infos = {}
        self.unmatched = set()
        self._scanned = self._reviewed = 0
        self._fresh = set()
        self._counts = {s: 0 for s in Status}
        self.endResetModel()
        if dataset is not None and self.names:
            self._thread = QThread()
            self._generation += 1
            self._worker = _StatusWorker(dataset, self._scan_names, self.labels,
                                         self._generation)
            self._worker.moveToThread(self._thread)
            self._worker.batch.connect(self._batch)
            self._thread.started.connect(self._worker.run)
            self._thread.start()
        self.progress_changed.emit()

    def stop_scan(self) -> None:
        if self._thread is not None and self._worker is not None:
            self._worker.stopped = True
            self._worker.batch.disconnect(self._batch)
            self._thread.quit()
            self._thread.wait()
            self._thread = self._worker = None

    def scan_complete(self) -> bool:
        """Every file's status is known."""
        return self._scanned >= len(self.names)

    def review_complete(self) -> bool:
        """Every file was also fully read and reviewed (issue counts known)."""
        return self._reviewed >= len(self.names)

    def _batch(self, generation: int, start: int, infos: list[FileInfo], full: bool) -> None:
        if generation != self._generation:
            return  # a late batch from the folder that was open before
        names = self._scan_names[start:start + len(infos)]
        for name, info in zip(names, infos, strict=True):
            if name not in self._fresh:
                self._put(name, info)
        if full:
            self._reviewed += len(infos)
        else:
            self._scanned += len(infos)
        if names:  # rows added since the scan began moved some of these down
            rows = [self._row[n] for n in (names[0], names[-1])]
            self.dataChanged.emit(self.index(min(rows)), self.index(max(rows)))
        self.progress_changed.emit()
        if not full and self.scan_complete():
            self.scan_finished.emit()

    def add_names(self, names: list[str], infos: list[FileInfo]) -> None:
        """Images that appeared in the folder (``names`` in the folder's order, each with its
        info, read now): inserted as rows where that order puts them, so the current row, the
        selection and the filter stay as they were."""
        for name, info in zip(names, infos, strict=True):
            if name in self._row:
                continue
            row = bisect.bisect_right(self.names, natural_key(name), key=natural_key)
            self.beginInsertRows(QModelIndex(), row, row)
            self.names.insert(row, name)
            self._put(name, info)
            self._fresh.add(name)
            self._scanned += 1  # read now: the scan of the folder as opened does not count it
            self._reviewed += 1
            self.endInsertRows()
        self._row = {n: i for i, n in enumerate(self.names)}
        self.progress_changed.emit()

    def finish_scan(self) -> None:
        """Wait until every file is fully read and reviewed (tests and benchmarks)."""
        while not self.review_complete():
            QCoreApplication.processEvents()
            QThread.msleep(1)

    def set_info(self, name: str, info: FileInfo) -> None:
        self._put(name, info)
        self._fresh.add(name)
        row = self._row.get(name)
        if row is not None:
            self.dataChanged.emit(self.index(row), self.index(row))
        self.progress_changed.emit()

    def set_unmatched(self, names: set[str]) -> None:
        self.unmatched = set(names)
        if self.names:
            self.dataChanged.emit(self.index(0), self.index(len(self.names) - 1))

    def row_of(self, name: str) -> int:
        return self._row.get(name, -1)

    def rowCount(self, parent: QModelIndex = QModelIndex()) -> int:  # noqa: N802, B008
        return 0 if parent.isValid() else len(self.names)

    def data(self, index: QModelIndex, role: int = Qt.ItemDataRole.DisplayRole):  # noqa: ANN201
        if not index.isValid():
            return None
        name = self.names[index.row()]
        info = self.infos.get(name)
        if role == Qt.ItemDataRole.DisplayRole:
            if info is None:
                return self._rank_tag(name) + name
            extra = f" {info.boxes}b/{info.relations}r" if info.boxes else ""
            flag = (f"  ⚠ {info.issues} issue{'s' if info.issues > 1 else ''}" if info.issues
                    else (f", {info.flagged} flagged" if info.flagged else ""))
            pose = "  [no pose]" if name in self.unmatched else ""
            status = "propagated, check it" if info.propagated else info.status.value
            return f"{self._rank_tag(name)}{name}  — {status}{extra}{flag}{pose}"
        if role == Qt.ItemDataRole.ForegroundRole and info is not None:
            return PROPAGATED_COLOUR if info.propagated else STATUS_COLOURS[info.status]
        if role == Qt.ItemDataRole.ToolTipRole:
            tips = [self._spelled(name, info)] if info is not None else []
            if info is not None and info.error:
                tips.append(info.error)
            n = self.ranking.counts.get(name) if self.ranking is not None else None
            if n is not None:
                tips.append(f"{n} disagreement{'' if n == 1 else 's'} with the loaded "
                            "predictions (the Predictions dock lists them)")
            return "\n".join(tips) or None
        if role == Qt.ItemDataRole.UserRole:
            return name
        if role == RANK_ROLE:
            rank = self.ranking.rank_of(name) if self.ranking is not None else None
            return index.row() if rank is None else rank - len(self.names)  # ranked first
        return None

    def _spelled(self, name: str, info: FileInfo) -> str:
        """The row in words, whole: a narrow dock cut "⚠ 1 issue" off, and "4b/12r" was
        never explained."""
        status = "propagated, check it" if info.propagated else info.status.value
        parts = [f"{info.boxes} box{'es' if info.boxes != 1 else ''}",
                 f"{info.relations} relation{'s' if info.relations != 1 else ''}"]
        if info.issues:
            parts.append(f"{info.issues} issue{'s' if info.issues != 1 else ''} (N goes there)")
        elif info.flagged:
            parts.append(f"{info.flagged} flagged")
        if name in self.unmatched:
            parts.append("no robot pose within the tolerance")
        return f"{name}: {status}, " + ", ".join(parts)

    def _rank_tag(self, name: str) -> str:
        """'◆ 3  ' before a ranked frame's name: its disagreements, where a narrow list
        still shows them (the tooltip says it in words)."""
        n = self.ranking.counts.get(name) if self.ranking is not None else None
        return "" if n is None else f"◆ {n}  "

    def rank_keys(self) -> list[int]:
        """RANK_ROLE of every row, in row order (the sort key, read once per ranking)."""
        n, rank_of = len(self.names), (self.ranking.rank_of if self.ranking is not None
                                        else lambda _name: None)
        return [row if (rank := rank_of(name)) is None else rank - n
                for row, name in enumerate(self.names)]

    def ranking_changed(self) -> None:
        if self.names:
            self.dataChanged.emit(self.index(0), self.index(len(self.names) - 1))

    def _put(self, name: str, info: FileInfo) -> None:
        """Store a status and keep the per-status counts current (no O(files) recount)."""
        old = self.infos.get(name)
        if old is not None:
            self._counts[old.status] -= 1
        self.infos[name] = info
        self._counts[info.status] += 1

    def counts(self) -> dict[Status, int]:
        return dict(self._counts)

    def progress_text(self) -> str:
        c = self.counts()
        labelled = c[Status.ANNOTATED] + c[Status.VERIFIED]
        text = f"{labelled} / {len(self.names)} labelled, {c[Status.VERIFIED]} verified"
        if c[Status.UNREADABLE]:
            text += f", {c[Status.UNREADABLE]} unreadable"
        if not self.scan_complete():
            text += f" (reading {len(self.infos)} / {len(self.names)}…)"
        return text


class FilesPanel(QWidget):
    activated = pyqtSignal(str)

    def __init__(self, labels: LabelSet | None = None, ranking: FrameRanking | None = None
                 ) -> None:
        super().__init__()
        self.ranking = ranking
        self.model = FileListModel(labels, ranking)
        self.proxy = RankSortProxy(self)
        self.proxy.setSourceModel(self.model)
        self.proxy.setSortRole(RANK_ROLE)
        self.order = QComboBox()
        self.order.addItems(ORDERS)
        self.order.setToolTip("Order of the list (and of D/A). 'Most disagreement first' ranks "
                              "frames by how much a loaded model's predictions and the labels "
                              "disagree, and N then steps down that ranking; it needs "
                              "predictions (File → Load Predictions…)")
        self.order.setEnabled(False)
        self.order.currentIndexChanged.connect(
            lambda i: ranking.set_active(i == 1) if ranking is not None else None)
        self.proxy.setFilterCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
        # The name alone: the row's text also holds "◆ 3", "4b/12r" and the status, so "3"
        # or "an" matched counts and "annotated" in every row.
        self.proxy.setFilterRole(Qt.ItemDataRole.UserRole)
        self.filter = QLineEdit()
        self.filter.setPlaceholderText("Filter file names")
        self.filter.setToolTip("Show only files whose name contains this text (any case); "
                               "the counts, status and disagreements in a row are not searched")
        self.filter.setClearButtonEnabled(True)
        self.filter.textChanged.connect(self.proxy.setFilterFixedString)
        self.filter.textChanged.connect(lambda _text: self._show_progress())
        self.view = QListView()
        self.view.setModel(self.proxy)
        self.view.setUniformItemSizes(True)
        self.view.activated.connect(self._activated)
        self.view.clicked.connect(self._activated)
        self.progress = QLabel()
        layout = QVBoxLayout(self)
        layout.setContentsMargins(3, 3, 3, 3)  # rows, not margins, at 1366x768
        layout.setSpacing(3)
        top = QHBoxLayout()
        top.setSpacing(3)
        top.addWidget(self.filter, 1)
        top.addWidget(self.order)
        layout.addLayout(top)
        layout.addWidget(self.view, 1)
        layout.addWidget(self.progress)
        self.model.progress_changed.connect(self._show_progress)
        if ranking is not None:
            ranking.observers.append(self._ranking_changed)

    def _show_progress(self) -> None:
        """The counts line; while the filter hides rows it says how many it shows (the line
        counted the whole folder under a 4-row list, and D/A stop at the filter's ends)."""
        text = self.model.progress_text()
        if self.filter.text():
            text += f" · filter shows {self.proxy.rowCount()}"
        self.progress.setText(text)

    def _ranking_changed(self) -> None:
        """The ranking changed: counts in the rows, the Order box and the sort follow it."""
        ranking = self.ranking
        if ranking is None:
            return
        self.order.setEnabled(ranking.available)
        if self.order.currentIndex() != int(ranking.active):
            self.order.setCurrentIndex(int(ranking.active))
        with self.proxy.sorting_by(self.model.rank_keys()):  # the re-sort the rows' change
            self.model.ranking_changed()  # starts (and the one below) reads each key once
            if ranking.active:
                self.proxy.sort(0, Qt.SortOrder.AscendingOrder)
            else:
                self.proxy.sort(-1)  # the folder's order

    def _activated(self, index: QModelIndex) -> None:
        self.activated.emit(self.proxy.data(index, Qt.ItemDataRole.UserRole))

    def visible_names(self) -> list[str]:
        return [self.proxy.data(self.proxy.index(r, 0), Qt.ItemDataRole.UserRole)
                for r in range(self.proxy.rowCount())]

    def prefetch_order(self, name: str, direction: int = 1) -> list[str]:
        """What to decode next: two ahead in the stepping direction, then one behind."""
        ahead = 1 if direction >= 0 else -1
        first = self.neighbour(name, ahead)
        second = self.neighbour(first, ahead) if first is not None else None
        return [n for n in (first, second, self.neighbour(name, -ahead)) if n is not None]

    def neighbour(self, name: str, step: int) -> str | None:
        """The next/previous visible file after ``name`` (filter respected)."""
        row = self.model.row_of(name)
        if row < 0:
            return None
        proxy_row = self.proxy.mapFromSource(self.model.index(row)).row()
        if proxy_row < 0:
            return None
        target = proxy_row + step
        if 0 <= target < self.proxy.rowCount():
            return self.proxy.data(self.proxy.index(target, 0), Qt.ItemDataRole.UserRole)
        return None

    def no_neighbour_text(self, delta: int) -> str:
        """What D (delta 1) / A (-1) say where there is no next / previous visible file."""
        shown, total = self.proxy.rowCount(), len(self.model.names)
        if shown < total:
            return (f"No {'next' if delta > 0 else 'previous'} image: the file filter shows "
                    f"{shown} of {total} (clear it to step through all)")
        return f"This is the {'last' if delta > 0 else 'first'} image"

    def next_with_issues(self, name: str) -> str | None:
        """The next visible file after ``name`` (wrapping) whose review found issues."""
        names = self.visible_names()
        if name not in names:
            return None
        start = names.index(name)
        for step in range(1, len(names)):
            cand = names[(start + step) % len(names)]
            info = self.model.infos.get(cand)
            if info is not None and (info.issues or info.status == Status.UNREADABLE):
                return cand
        return None

    def show_current(self, name: str) -> None:
        row = self.model.row_of(name)
        if row >= 0:
            idx = self.proxy.mapFromSource(self.model.index(row))
            self.view.setCurrentIndex(idx)
            self.view.scrollTo(idx)
