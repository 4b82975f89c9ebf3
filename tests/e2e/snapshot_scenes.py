"""Canvas snapshot scenes: each builds a real window in a known state; test_canvas_snapshots.py
compares what the canvas shows with a reference PNG in ``snapshot_refs/`` (how:
tests/snapshot_compare.py). Regenerate the references with ``python -m tests.e2e.snapshots
--update`` (tests/e2e/snapshots.py).

Add a scene: a function taking a ``Scenes`` (which builds windows and demo data) that leaves the
window as the user would see it, decorated with ``@scene("name")``; run the command above once
to write its reference, and look at it.

Deterministic by construction: the canvas is sized to SIZE with the docks hidden (other
layout changes do not move it), the mouse is never over it unless the scene puts it there, and
the references record the font offscreen Qt used (fontconfig's sans-serif, DejaVu Sans on the
project's machine image): on another font the comparison is skipped with that reason.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable
from dataclasses import dataclass

from gui_helpers import click, key, on_screen, pan
from PyQt5.QtCore import QPoint, QPointF, Qt
from PyQt5.QtGui import QFont, QFontInfo
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QDockWidget

REFS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "snapshot_refs")
SIZE = (560, 340)  # the canvas viewport, in pixels: small references, every detail readable

SCENES: dict[str, Callable[[Scenes], object]] = {}


def scene(name: str) -> Callable[[Callable[[Scenes], object]], Callable[[Scenes], object]]:
    def register(build: Callable[[Scenes], object]) -> Callable[[Scenes], object]:
        SCENES[name] = build
        return build
    return register


def font_signature() -> str:
    return QFontInfo(QFont()).family()


def meta_path() -> str:
    return os.path.join(REFS, "meta.json")


def reference_font() -> str | None:
    try:
        with open(meta_path(), encoding="utf-8") as f:
            return json.load(f).get("font")
    except FileNotFoundError:
        return None


@dataclass
class Scenes:
    """What a scene builder gets: the window factory and a scratch folder."""

    make_window: Callable
    tmp_path: object

    def window(self, image_dir, save_dir=None):
        window = self.make_window(image_dir, save_dir)
        for dock in window.findChildren(QDockWidget):
            dock.hide()
        window.view.setHorizontalScrollBarPolicy(Qt.ScrollBarAlwaysOff)  # zoomed or not,
        window.view.setVerticalScrollBarPolicy(Qt.ScrollBarAlwaysOff)  # the canvas keeps SIZE
        frame = window.view.frameWidth()
        window.view.setFixedSize(SIZE[0] + 2 * frame, SIZE[1] + 2 * frame)
        settle(window)
        window.view.fit_window()
        return window

    def demo(self, name: str = "demo") -> dict[str, str]:
        from labelimg_rel.demo import write_demo

        return write_demo(str(self.tmp_path / name), n=6, width=480, height=270)


def settle(window) -> None:
    """Scan, decode and lay out everything, so the next paint is the final picture."""
    window.files_panel.model.finish_scan()
    window.loader.settle()
    for _ in range(5):
        QApplication.processEvents()
        QTest.qWait(10)
    window.view.release_frame()
    window.scene.ensure_layout()


def shoot(window):
    """The canvas as it is on the screen now (the backing store: ghosts included)."""
    settle(window)
    assert window.view.viewport().size().width() == SIZE[0], "canvas not at its fixed size"
    return on_screen(window.view.viewport())


# ---- scenes ------------------------------------------------------------------------------
@scene("demo_frame")
def demo_frame(s: Scenes):
    """The first demo frame with its pose: 4 boxes, 12 relations, info box, end effector."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    return window


@scene("dense_10_boxes")
def dense_10_boxes(s: Scenes):
    """10 boxes with all 90 relations: plates that found no room are hidden."""
    from PIL import Image

    from labelimg_rel.formats.voc import write_voc
    from labelimg_rel.model import ImageAnnotation
    from labelimg_rel.spatial import all_pair_relations

    folder = s.tmp_path / "ten"
    folder.mkdir()
    Image.new("RGB", (960, 540), (150, 110, 75)).save(folder / "ten.png")
    ann = ImageAnnotation(filename="ten.png", width=960, height=540)
    labels = ("red container", "orange container", "yellow container", "robot manipulator")
    for k in range(10):
        x, y = 60 + (k % 4) * 220 + (k // 4) * 75, 50 + (k // 4) * 165
        ann.add_box(labels[k % 4], (x, y, x + 110, y + 95))
    for subj, pred, obj in all_pair_relations(list(ann.boxes.values())):
        ann.add_relation(subj, pred, obj)
    write_voc(ann, folder / "ten.xml")
    return s.window(folder)


@scene("focus")
def focus(s: Scenes):
    """A clicked box: its outgoing arrows blue, incoming magenta, the rest dimmed."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    click(window, *_clear_spot(window, 2))
    assert window.scene.focus_box == 2
    QTest.mouseMove(window.view.viewport(), QPoint(2, SIZE[1] - 2))  # off the boxes
    return window


def _clear_spot(window, box_id: int) -> tuple[float, float]:
    """A point inside the box that no arrow or plate covers: a click there selects the box."""
    from labelimg_rel.gui.canvas.items import BoxItem

    box = window.doc.ann.boxes[box_id]
    for fy in (0.9, 0.75, 0.6, 0.45, 0.3, 0.15):
        for fx in (0.5, 0.3, 0.7, 0.15, 0.85):
            x, y = box.xmin + fx * box.width, box.ymin + fy * box.height
            if isinstance(window.scene._top_item(QPointF(x, y)), BoxItem):
                return x, y
    raise AssertionError(f"box {box_id} is covered by arrows everywhere")


@scene("carried_boxes")
def carried_boxes(s: Scenes):
    """D onto an unlabelled frame: the carried boxes and their relations, pending."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.open_image(window.dataset.images[2])
    key(window, Qt.Key_D)
    assert window.carry.pending
    return window


@scene("panned")
def panned(s: Scenes):
    """Zoomed in and middle-dragged: the info box repainted in its corner, no ghost."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.view.zoom_by(2.0)
    settle(window)
    window.view.centerOn(240, 135)
    settle(window)
    pan(window, QPoint(SIZE[0] // 2, SIZE[1] // 2), QPoint(-30, -20))
    return window


@scene("suggestions_pending")
def suggestions_pending(s: Scenes):
    """G on a frame with boxes and no relations: every suggested arrow dashed, pending."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    bare = next(name for name in window.dataset.images
                if window.dataset.annotation_path(name)
                and not window.dataset.info(name).relations)
    window.open_image(bare)
    settle(window)
    key(window, Qt.Key_G)
    assert window.suggestions
    return window


@scene("relation_selected")
def relation_selected(s: Scenes):
    """A relation picked in the Predicates table: its arrow and plate stand out."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    rid = sorted(window.doc.ann.relations)[0]
    window.selection_views.relations_picked([rid])
    assert window.scene.selected_relation_ids() == [rid]
    return window


@scene("box_being_drawn")
def box_being_drawn(s: Scenes):
    """W, then the drag under way: the rubber band follows the mouse, nothing made yet."""
    from PyQt5.QtCore import QEvent
    from PyQt5.QtGui import QMouseEvent

    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    key(window, Qt.Key_W)
    viewport = window.view.viewport()
    start, end = QPoint(330, 190), QPoint(520, 310)  # clear of the info box
    QTest.mousePress(viewport, Qt.LeftButton, Qt.NoModifier, start)
    for i in range(1, 7):
        p = start + (end - start) * i / 6
        QApplication.sendEvent(viewport, QMouseEvent(QEvent.MouseMove, QPointF(p), Qt.LeftButton,
                                                     Qt.LeftButton, Qt.NoModifier))
    boxes = len(window.doc.ann.boxes)
    settle(window)
    assert len(window.doc.ann.boxes) == boxes  # the box comes on release
    return window


@scene("calibration_click")
def calibration_click(s: Scenes):
    """Calibrating: the end-effector click's marker on the frame, beside the projection."""
    demo = s.demo()
    window = s.window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.acts.calibrate.trigger()
    click(window, 300, 90)
    assert list(window.calibration.clicks) == [window.current]
    QTest.mouseMove(window.view.viewport(), QPoint(2, SIZE[1] - 2))  # off the marker
    return window
