"""Space after Space through unlabelled frames: each frame's carry preview re-points the dashed
boxes, labels and arrows of the one before instead of building them anew (a few ms per step),
and draws the very same pixels a first preview does."""

from PyQt5.QtCore import Qt
from PyQt5.QtWidgets import QGraphicsRectItem

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import key

T0, PERIOD = 1_650_000_000_000_000_000, 200_000_000
BOXES = (("red container", (10, 60, 40, 85)), ("orange container", (60, 60, 90, 85)),
         ("robot manipulator", (50, 5, 120, 40)))


def _frames(folder, n: int) -> None:
    for i in range(n):  # one colour: frames differ only in what is drawn on them
        make_image(folder / f"{T0 + i * PERIOD}.png", (160, 90), (90, 120, 120))
    first = ImageAnnotation(filename=f"{T0}.png", width=160, height=90, verified=True)
    for label, rect in BOXES:
        first.add_box(label, rect)
    write_voc(first, folder / f"{T0}.xml")


def _preview_items(window) -> set[int]:
    """The preview's items in the scene (boxes, labels, plates, the arrow layer)."""
    z = window.carry.preview.layer.zValue()
    return {id(i) for i in window.scene.items() if i.topLevelItem().zValue() in (z, z + 0.5)}


def _grab(window, qtbot):
    """The canvas once its frame's pixels are in (they load off the GUI thread)."""
    qtbot.waitUntil(lambda: not window.scene.pixmap_item.pixmap().isNull())
    window.view.viewport().repaint()
    return window.view.viewport().grab().toImage()


def test_stepping_between_unlabelled_frames_reuses_the_carry_preview(make_window, tmp_path,
                                                                     qtbot):
    _frames(tmp_path / "seq", 4)
    window = make_window(tmp_path / "seq")
    preview = window.carry.preview
    key(window, Qt.Key_D)  # frame 1: frame 0's boxes offered
    assert window.carry.pending and len(preview.boxes) == 3 and preview.arrows
    boxes, arrows = list(preview.boxes), list(preview.arrows)
    items = _preview_items(window)
    first = _grab(window, qtbot)
    # The frame and the labels above it (the file name's banner above them differs).
    frame = window.view.mapFromScene(window.scene.image_rect()).boundingRect() \
        .adjusted(-4, -24, 4, 4)

    key(window, Qt.Key_Space)  # accept + verify + next: frame 2 gets frame 1's boxes offered
    assert window.doc.name.startswith(str(T0 + 2 * PERIOD)) and window.carry.pending
    assert all(a is b for a, b in zip(preview.boxes, boxes, strict=True))
    assert len(preview.arrows) == len(arrows)
    assert all(a is b for a, b in zip(preview.arrows, arrows, strict=True))
    assert [(i.childItems()[0].text()) for i in preview.boxes] == [f"{b[0]} ?" for b in BOXES]
    assert _preview_items(window) == items  # nothing added to the scene

    second = _grab(window, qtbot)
    assert second.copy(frame) == first.copy(frame)  # the same dashes, labels and arrows

    key(window, Qt.Key_Escape)  # discarded: nothing of the preview is drawn
    assert not window.carry.pending
    assert not [i for i in window.scene.items()
                if isinstance(i, QGraphicsRectItem) and i.isVisible() and id(i) in items]
    assert not preview.layer.isVisible()
    assert _grab(window, qtbot).copy(frame) != first.copy(frame)
