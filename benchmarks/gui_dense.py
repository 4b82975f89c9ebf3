"""Dense frames for bench_gui.py: the keys a reviewer presses on a frame with many boxes, timed
in the real window from the key to the canvas painted with the result.

One frame per size (boxes on a grid, no relations yet): G (suggest a relation for every
unrelated pair: n*(n-1) of them), Enter (accept them all, one undo step), undo and redo of
that step (what Ctrl+Z and Ctrl+Shift+Z trigger), then Del on the box with the most
relations (2*(n-1) of them).
"""

from __future__ import annotations

import os
import statistics
import time
from collections.abc import Callable

from PyQt5.QtCore import QCoreApplication, QEventLoop, Qt
from PyQt5.QtGui import QImage
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.model import ImageAnnotation

LABELS = ("red container", "orange container", "yellow container", "robot manipulator")


def write_frame(folder: str, boxes: int, width: int = 1920, height: int = 1080) -> None:
    """One image with ``boxes`` boxes on a grid, each label in turn, no relations."""
    os.makedirs(folder, exist_ok=True)
    image = QImage(width, height, QImage.Format.Format_RGB32)
    image.fill(Qt.GlobalColor.darkGray)
    image.save(os.path.join(folder, "dense.png"))
    ann = ImageAnnotation(filename="dense.png", width=width, height=height)
    cols = max(1, round((boxes * width / height) ** 0.5))
    rows = -(-boxes // cols)
    cw, ch = width // cols, height // rows
    for k in range(boxes):
        x, y = (k % cols) * cw + cw // 6, (k // cols) * ch + ch // 6
        ann.add_box(LABELS[k % len(LABELS)], (x, y, x + cw * 2 // 3, y + ch * 2 // 3))
    with open(os.path.join(folder, "dense.xml"), "wb") as fh:
        fh.write(to_voc_bytes(ann))


def _until_painted(probe, timeout: float = 120.0) -> float:  # noqa: ANN001 - bench_gui's probe
    start = time.perf_counter()
    while not probe.painted():
        if time.perf_counter() - start > timeout:
            raise TimeoutError
        QCoreApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents
                                       | QEventLoop.ProcessEventsFlag.WaitForMoreEvents)
    return time.perf_counter()


def _timed(window, probe, act: Callable[[], None]) -> float:  # noqa: ANN001
    """From the key to the canvas painted after it (the probe is armed before the key)."""
    for _ in range(5):
        QCoreApplication.processEvents()
    probe.arm()
    t = time.perf_counter()
    act()
    return (_until_painted(probe) - t) * 1e3


def measure_dense(window, probe, folder: str, boxes: int, repeats: int = 3  # noqa: ANN001
                  ) -> dict[str, object]:
    """Median ms of G, Enter, undo, redo and Del on a frame of ``boxes`` boxes; the window is
    left on that frame (its edits undone, nothing saved)."""
    write_frame(folder, boxes)
    window.acts.autosave.setChecked(False)
    window.open_dir(folder, folder)
    window.loader.settle()
    view = window.view
    view.setFocus()
    times: dict[str, list[float]] = {k: [] for k in ("G", "Enter", "undo", "redo", "delete")}
    relations = 0
    for _ in range(repeats):
        times["G"].append(_timed(window, probe, window.acts.suggest.trigger))
        times["Enter"].append(_timed(window, probe,
                                     lambda: QTest.keyClick(view, Qt.Key.Key_Return)))
        relations = len(window.doc.ann.relations)
        group, stack = window.doc.undo_group, window.doc.undo_stack  # what Ctrl+Z triggers
        times["undo"].append(_timed(window, probe, group.undo))
        times["redo"].append(_timed(window, probe, group.redo))
        busiest = max(window.doc.ann.boxes, key=lambda b: sum(
            b in (r.subject_id, r.object_id) for r in window.doc.ann.relations.values()))
        window.scene.select_only([busiest])
        times["delete"].append(_timed(window, probe, window.acts.delete.trigger))
        while stack.canUndo():  # back to the frame without relations
            stack.undo()
        window.suggestions.clear()
    out: dict[str, object] = {"boxes": boxes, "relations": relations}
    out.update({f"{k}_ms": round(statistics.median(v), 1) for k, v in times.items()})
    window.doc.mark_saved()
    return out
