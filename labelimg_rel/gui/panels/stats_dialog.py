"""View → Dataset Statistics: what the folder holds, as bar charts painted in the window.

The figures are ``dataset_stats`` (the ones ``labelimg-rel stats`` prints), read off the GUI
thread so a large folder never freezes annotating; a progress bar counts the files read, and a
second Refresh or closing the window stops a read in flight (the window's native window says it
was hidden: no event filter on the window). The predicate chart carries the long
tail ("'left of' is 40 % of relations; 2 predicates cover 50 %, …"), the reason SGG papers
report mean recall. *Save as PNG…* writes the same figures with ``stats_plot.write_png``.
"""

from __future__ import annotations

import copy
import os
import statistics
import threading
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field

from PyQt5.QtCore import QObject, QSize, Qt, QThread, pyqtSignal
from PyQt5.QtGui import QColor, QPainter, QPaintEvent, QPen, QWindow
from PyQt5.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFrame,
    QHBoxLayout,
    QLabel,
    QMessageBox,
    QProgressBar,
    QPushButton,
    QScrollArea,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from ...dataset import Dataset
from ...errors import AnnotationFileError
from ...model import ImageAnnotation, LabelSet
from ...pose_track import PoseTrack
from ...sgg_eval import Evaluation
from ...stats import DatasetStats, dataset_stats
from ...stats_plot import write_png
from ..document import AnnotationDocument
from ..reporting import Reporter
from .predictions_ranking import headline

MAX_BARS, MAX_TRIPLES, MAX_BINS = 30, 15, 16
COLOURS = {"classes": QColor(70, 130, 180), "predicates": QColor(60, 160, 90),
           "triples": QColor(200, 120, 40), "boxes": QColor(120, 110, 180),
           "relations": QColor(150, 110, 150), "recall_all": QColor(130, 50, 200),
           "recall_robot": QColor(170, 90, 60)}
BAR_H, GAP, PAD = 16, 4, 8


@dataclass
class ChartSection:
    """One chart as painted: the bars' (label, count) top down, and dashed lines after the
    bar indices in ``marks`` (the predicates that cover 50 % and 90 %)."""

    key: str
    title: str
    bars: list[tuple[str, int]]
    note: str = ""
    marks: dict[int, str] = field(default_factory=dict)
    unit: str = ""  # after each bar's number ("%" for recall)


@dataclass
class StatsInputs:
    """What the Statistics view reads, handed in by the window (it never sees the window)."""

    dataset: Callable[[], Dataset | None]
    labels: LabelSet
    poses: Callable[[], tuple[PoseTrack | None, float]]  # the synced track, tolerance in ms
    doc: AnnotationDocument
    save_edits: Callable[[], object]  # the window's usual save (or question) for the open image
    report: Reporter  # status messages
    evaluation: Callable[[], Evaluation | None]  # the loaded model's last scoring, if any


def recall_sections(ev: Evaluation | None) -> list[ChartSection]:
    """The loaded predictions' SGB figures (from the Predictions dock's last scoring): recall
    per predicate as bars, over all relations and over those involving the robot."""
    if ev is None:
        return []
    out = []
    for subset, title in (("all", "all relations"), ("robot", "relations involving the robot")):
        f = ev.figures(subset)
        per = f.per_predicate["gc"]
        bars = [(p, int(round(100 * v))) for p in ev.predicates
                if (v := per[p][50]) is not None]
        out.append(ChartSection(f"recall_{subset}", f"Model recall@50 per predicate, {title} "
                                          f"({f.relations} in {f.images} frames)", bars,
                                headline(ev) if subset == "all" else "", unit="%"))
    return out


def dialog_title(dataset: Dataset, with_model: bool) -> str:
    """What the dialog holds and of which folders: it named only the image folder's last
    part ("images", as most datasets call it) and not the model recall it showed too."""
    def tail(path: str) -> str:
        return "/".join(os.path.normpath(os.path.abspath(path)).split(os.sep)[-2:])

    where = tail(dataset.image_dir)
    if os.path.abspath(dataset.save_dir) != os.path.abspath(dataset.image_dir):
        where += f" (labels in {tail(dataset.save_dir)})"
    held = "labels and the model's recall@50" if with_model else "labels"
    return f"Dataset Statistics — {held} of {where}"


def mark_tag(share: str) -> str:
    """The words on a dashed cover line ("50 % of relations ↑"): never "50 % above", which
    read as the predicate "above" printed beside it."""
    return f"{share} of relations \u2191"


def long_tail_text(st: DatasetStats) -> str:
    """The long-tail line, e.g. "'left of' is 40 % of relations; 2 predicates cover 50 %, 4
    cover 90 %": how far a model that says the head predicate gets on recall."""
    tail = st.long_tail()
    if not tail["head"]:
        return "no relations yet"
    n50, n90 = tail["for_50"], tail["for_90"]
    first = f"{n50} predicate covers 50 %" if n50 == 1 else f"{n50} predicates cover 50 %"
    second = f"{n90} covers 90 %" if n90 == 1 else f"{n90} cover 90 %"
    return f"'{tail['head']}' is {tail['head_share'] * 100:.0f} % of relations; {first}, {second}"


def _histogram(values: list[int], unit: str) -> list[tuple[str, int]]:
    """Images per count ("3 boxes": 5), in equal-width ranges when there are many counts."""
    if not values:
        return []
    low, high = min(values), max(values)
    width = max(1, -(-(high - low + 1) // MAX_BINS))
    bins = Counter((v - low) // width for v in values)
    out = []
    for b in range(max(bins) + 1):
        start = low + b * width
        name = f"{start} {unit}" if width == 1 else f"{start}-{start + width - 1} {unit}"
        out.append((name, bins.get(b, 0)))
    return out


def _limited(counter: Counter, limit: int) -> tuple[list[tuple[str, int]], str]:
    bars = [(str(k), n) for k, n in counter.most_common(limit)]
    rest = len(counter) - len(bars)
    return bars, (f"and {rest} more, {sum(counter.values()) - sum(n for _k, n in bars)} in all"
                  if rest > 0 else "")


def chart_model(st: DatasetStats) -> list[ChartSection]:
    """The charts the dialog paints, top down (pure: the tests compare it with the counts)."""
    classes, classes_more = _limited(st.classes, MAX_BARS)
    predicates, predicates_more = _limited(st.predicates, MAX_BARS)
    tail = st.long_tail()
    marks: dict[int, str] = {}
    if tail["head"]:
        for share in (50, 90):
            at = tail[f"for_{share}"] - 1
            marks[at] = f"{marks[at]} and {share} %" if at in marks else f"{share} %"
    triples = [(f"{s} · {p} · {o}", n) for (s, p, o), n in st.triples.most_common(MAX_TRIPLES)]
    return [
        ChartSection("classes", f"Boxes per class ({sum(st.classes.values())})", classes,
                     classes_more),
        ChartSection("predicates", f"Relations per predicate ({sum(st.predicates.values())})",
                     predicates, "; ".join(filter(None, [long_tail_text(st), predicates_more])),
                     {i: m for i, m in marks.items() if i < len(predicates) - 1}),
        ChartSection("triples", f"Top (subject, predicate, object) triples ({len(triples)} of "
                                f"{len(st.triples)})", triples),
        ChartSection("boxes", "Labelled images by number of boxes",
                     _histogram(st.boxes_per_image, "boxes")),
        ChartSection("relations", "Labelled images by number of relations",
                     _histogram(st.relations_per_image, "relations")),
    ]


def summary_text(st: DatasetStats) -> str:
    def spread(values: list[int]) -> str:
        if not values:
            return "none"
        return (f"median {statistics.median(values):g} (min {min(values)}, max {max(values)}, "
                f"mean {statistics.fmean(values):.1f})")

    poses = "no pose file" if st.poses_matched is None else \
        f"{st.poses_matched} of {st.images} with a matched pose"
    return (f"<b>{st.images} images</b>: {st.labelled} labelled, {st.verified} verified, "
            f"{st.with_issues} with issues, {len(st.unreadable)} unreadable; {poses}<br>"
            f"{sum(st.classes.values())} boxes, {sum(st.predicates.values())} relations. Per "
            f"labelled image: boxes {spread(st.boxes_per_image)}; relations "
            f"{spread(st.relations_per_image)}")


class BarChart(QWidget):
    """One horizontal bar chart painted with QPainter; ``section`` is what it shows."""

    def __init__(self, section: ChartSection, colour: QColor) -> None:
        super().__init__()
        self.section, self.colour = section, colour
        self.setSizePolicy(QSizePolicy.Expanding, QSizePolicy.Fixed)
        self.setMinimumHeight(self.sizeHint().height())

    def _line(self) -> int:
        return self.fontMetrics().height() + 2

    def sizeHint(self) -> QSize:  # noqa: N802
        rows = max(1, len(self.section.bars))
        notes = 1 + bool(self.section.note)
        return QSize(600, PAD * 2 + self._line() * notes + rows * (BAR_H + GAP))

    def label_width(self) -> int:
        metrics = self.fontMetrics()
        widest = max((metrics.horizontalAdvance(label) for label, _n in self.section.bars),
                     default=0)
        return min(widest + 10, self.width() // 2)

    def paintEvent(self, _event: QPaintEvent | None) -> None:  # noqa: N802
        painter = QPainter(self)
        painter.fillRect(self.rect(), Qt.GlobalColor.white)
        metrics, line = self.fontMetrics(), self._line()
        bold = painter.font()
        bold.setBold(True)
        painter.setFont(bold)
        y = PAD
        painter.drawText(PAD, y + metrics.ascent(), self.section.title)
        painter.setFont(self.font())
        y += line
        if self.section.note:
            painter.setPen(QColor(90, 90, 90))
            painter.drawText(PAD, y + metrics.ascent(),
                             metrics.elidedText(self.section.note, Qt.TextElideMode.ElideRight,
                                                self.width() - 2 * PAD))
            y += line
        if not self.section.bars:
            painter.setPen(QColor(120, 120, 120))
            painter.drawText(PAD, y + metrics.ascent(), "none")
            return
        label_w = self.label_width()
        x0 = PAD + label_w
        count_w = PAD + max([metrics.horizontalAdvance(f"{n}{self.section.unit}  ")
                             for _l, n in self.section.bars]
                            + [metrics.horizontalAdvance(mark_tag(m))
                               for m in self.section.marks.values()])
        span = max(10, self.width() - x0 - count_w)
        top = 100 if self.section.unit == "%" else max(n for _l, n in self.section.bars) or 1
        text_dy = (BAR_H + metrics.ascent() - metrics.descent()) // 2
        for i, (label, count) in enumerate(self.section.bars):
            painter.setPen(Qt.GlobalColor.black)
            painter.drawText(PAD, y + text_dy,
                             metrics.elidedText(label, Qt.TextElideMode.ElideMiddle, label_w - 6))
            length = max(1, span * count // top)
            painter.fillRect(x0, y, length, BAR_H, self.colour)
            painter.drawText(x0 + length + 4, y + text_dy, f"{count}{self.section.unit}")
            if i in self.section.marks:
                painter.setPen(QPen(QColor(200, 40, 40), 1, Qt.PenStyle.DashLine))
                mark_y = y + BAR_H + GAP // 2
                painter.drawLine(PAD, mark_y, self.width() - PAD, mark_y)
                tag = mark_tag(self.section.marks[i])
                painter.drawText(self.width() - PAD - metrics.horizontalAdvance(tag),
                                 mark_y - 2, tag)
            y += BAR_H + GAP


class _Cancelled(Exception):
    """Raised in the worker to end a read that Refresh or closing stopped."""


class _Reader:
    """The dataset as dataset_stats reads it, counting files and stopping when asked."""

    def __init__(self, dataset: Dataset, stop: threading.Event, tick) -> None:  # noqa: ANN001
        self.images = list(dataset.images)
        self._dataset, self._stop, self._tick = dataset, stop, tick
        self._done = 0

    def load(self, name: str, problems: list | None = None, remember: bool = False
             ) -> tuple[ImageAnnotation | None, str | None]:
        if self._stop.is_set():
            raise _Cancelled
        self._done += 1
        if self._done % 25 == 0:
            self._tick(self._done)
        return self._dataset.load(name, problems, remember=False)


class StatsThread(QThread):
    """Computes DatasetStats once; ``computed``/``failed`` arrive in the GUI thread."""

    computed = pyqtSignal(object)
    failed = pyqtSignal(str)
    progress = pyqtSignal(int)

    def __init__(self, dataset: Dataset, labels: LabelSet, track: PoseTrack | None,
                 tolerance_ms: float, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.stop = threading.Event()
        self.reader = _Reader(dataset, self.stop, self.progress.emit)
        self.labels, self.track, self.tolerance_ms = copy.deepcopy(labels), track, tolerance_ms
        self.total = len(self.reader.images)

    def run(self) -> None:
        try:
            # the reader is no Dataset, but has what dataset_stats reads (images, load)
            st = dataset_stats(self.reader, self.labels, self.track,  # type: ignore[arg-type]
                               tolerance_ms=self.tolerance_ms)
        except _Cancelled:
            return
        except (AnnotationFileError, OSError, ValueError) as exc:
            self.failed.emit(str(exc))
            return
        self.computed.emit(st)


class StatsDialog(QDialog):
    """Non-modal: it stays open beside the canvas and Refresh re-reads the folder."""

    def __init__(self, inputs: StatsInputs, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.inputs = inputs
        self.watched: QWindow | None = None  # the window whose closing stops a read
        self.setWindowTitle("Dataset Statistics")
        self.stats: DatasetStats | None = None
        self.sections: list[ChartSection] = []
        self.charts: list[BarChart] = []
        self.reading: StatsThread | None = None
        self.summary = QLabel("")
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.note = QLabel("")
        self.note.setWordWrap(True)
        self.note.setStyleSheet("color: #a05000")
        self.busy = QProgressBar()
        self.busy.setFixedWidth(230)
        self.busy.setFormat("reading %v of %m files")
        self.busy.hide()
        self.body = QWidget()
        self.body.setStyleSheet("background: white")
        self.body_layout = QVBoxLayout(self.body)
        self.body_layout.setContentsMargins(0, 0, 0, 0)
        self.body_layout.setSpacing(0)
        self.scroller = QScrollArea()
        self.scroller.setWidget(self.body)
        self.scroller.setWidgetResizable(True)
        self.scroller.setFrameShape(QFrame.Shape.StyledPanel)
        self.refresh_button = QPushButton("Refresh")
        self.refresh_button.clicked.connect(self.refresh)
        self.png_button = QPushButton("Save as PNG…")
        self.png_button.clicked.connect(self.save_png)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(lambda: None if self.close() else None)
        row = QHBoxLayout()
        for widget in (self.refresh_button, self.png_button, self.busy):
            row.addWidget(widget)
        row.addStretch(1)
        row.addWidget(buttons)
        layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.note)
        layout.addWidget(self.scroller, 1)
        layout.addLayout(row)
        self.resize(760, 640)  # fits a 1366x768 screen with the taskbar and title bar

    def _watch_window(self) -> None:
        """The window's closing stops a read in flight: its native window's visibleChanged
        says so (a closed window is hidden; a minimised one stays visible). A signal, not an
        event filter on the window, which would see every event the window gets (PyQt once
        failed to wrap one of its QChildEvents)."""
        parent = self.parentWidget()
        top = parent.window() if parent is not None else None
        handle = top.windowHandle() if top is not None else None
        if handle is not None and handle is not self.watched:
            if self.watched is not None:
                try:
                    self.watched.visibleChanged.disconnect(self._window_visible)
                except (RuntimeError, TypeError):  # gone with its old native window
                    pass
            handle.visibleChanged.connect(self._window_visible)
            self.watched = handle

    def _window_visible(self, visible: bool) -> None:
        if not visible:
            self.stop()

    def refresh(self) -> None:
        """Save the open image's edits (the window's usual way), then read the folder anew."""
        inputs = self.inputs
        self.stop()
        dataset = inputs.dataset()
        if dataset is None:
            self.summary.setText("No folder open.")
            return
        if inputs.doc.is_dirty():
            inputs.save_edits()  # autosave, or the window's question when autosave is off
        unsaved = inputs.doc.is_dirty()  # kept open: cancelled, discarded or failed
        self.note.setText(f"Figures are from the files on disk: the unsaved edits of "
                          f"{inputs.doc.name} are not counted." if unsaved else "")
        self.note.setVisible(unsaved)
        track, tolerance_ms = inputs.poses()
        self._watch_window()  # shown by now, so it has its native window
        self.reading = thread = StatsThread(dataset, inputs.labels, track, tolerance_ms, self)
        thread.computed.connect(self._computed)
        thread.failed.connect(self._failed)
        thread.progress.connect(self.busy.setValue)
        thread.finished.connect(thread.deleteLater)
        self.busy.setRange(0, max(1, thread.total))
        self.busy.setValue(0)
        self.busy.show()
        self.refresh_button.setEnabled(False)
        self.png_button.setEnabled(False)
        self.setWindowTitle(dialog_title(dataset, False))  # the model's, once it is shown
        thread.start()

    def stop(self) -> None:
        """Stop and wait for a read in flight (it stops at the next file)."""
        thread, self.reading = self.reading, None
        if thread is not None:
            thread.computed.disconnect(self._computed)
            thread.failed.disconnect(self._failed)
            thread.stop.set()
            thread.wait()
        self.busy.hide()
        self.refresh_button.setEnabled(True)

    def _computed(self, st: DatasetStats) -> None:
        if self.sender() is not self.reading:
            return  # a read stopped after it had finished: a newer one is on its way
        self.stop()
        self.show_stats(st)

    def _failed(self, reason: str) -> None:
        if self.sender() is not self.reading:
            return
        self.stop()
        self.summary.setText(f"Cannot read the folder: {reason}")

    def show_stats(self, st: DatasetStats) -> None:
        self.stats = st
        self.summary.setText(summary_text(st))
        self.summary.setToolTip("\n".join(["Unreadable:"] + st.unreadable[:30])
                                if st.unreadable else "")
        evaluation = self.inputs.evaluation()
        self.sections = chart_model(st) + recall_sections(evaluation)
        dataset = self.inputs.dataset()
        if dataset is not None:
            self.setWindowTitle(dialog_title(dataset, evaluation is not None))
        for chart in self.charts:
            chart.deleteLater()
        self.charts = [BarChart(s, COLOURS[s.key]) for s in self.sections]
        while self.body_layout.count():
            self.body_layout.takeAt(0)
        for chart in self.charts:
            self.body_layout.addWidget(chart)
            chart.show()  # at once, not on the next event loop turn (a grab right away)
        self.body_layout.addStretch(1)
        self.png_button.setEnabled(True)

    def save_png(self) -> None:
        """The figures shown, as the PNG ``stats --plot`` writes; an existing file is replaced
        only when the user says yes to the file dialog's own question."""
        if self.stats is None:
            return
        dataset = self.inputs.dataset()
        folder = dataset.image_dir if dataset else ""
        dlg = QFileDialog(self, "Save statistics as PNG",
                          os.path.join(os.path.dirname(os.path.abspath(folder)), "stats.png"),
                          "PNG image (*.png)")
        dlg.setAcceptMode(QFileDialog.AcceptSave)
        dlg.setDefaultSuffix("png")
        dlg.setOption(QFileDialog.DontUseNativeDialog, True)
        accepted = dlg.exec_() == QFileDialog.Accepted
        files = dlg.selectedFiles()
        dlg.deleteLater()
        if not accepted or not files:
            return
        try:
            write_png(self.stats, files[0])
        except (AnnotationFileError, OSError) as exc:
            QMessageBox.warning(self, "Not saved", f"The chart was not written: {exc}")
            return
        self.last_png = files[0]
        self.inputs.report.message(f"Statistics written to {files[0]}", 6000)


def open_stats(window: QWidget, inputs: StatsInputs) -> StatsDialog:
    """View → Dataset Statistics…: one dialog per window (kept as its ``stats_dialog``),
    brought up and refreshed."""
    dlg = getattr(window, "stats_dialog", None)
    if not isinstance(dlg, StatsDialog):
        dlg = StatsDialog(inputs, window)
        setattr(window, "stats_dialog", dlg)  # noqa: B010 - the window's, by name
    dlg.show()
    dlg.raise_()
    dlg.activateWindow()
    dlg.refresh()
    return dlg
