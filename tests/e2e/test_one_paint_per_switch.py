"""D onto a decoded frame paints the canvas once: the plates are laid out before that frame,
not in a second full paint right after it (which doubled the cost of every step)."""

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import QEvent, QObject, Qt

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation
from labelimg_rel.spatial import all_pair_relations

FRAMES = 4
SIZE = (1920, 1080)


class PaintCounter(QObject):
    """Counts the paint events a widget receives (and what each painted, for the message)."""

    def __init__(self, widget) -> None:
        super().__init__(widget)
        self.paints = 0
        self.painted: list[tuple[int, int, int, int]] = []
        widget.installEventFilter(self)

    def eventFilter(self, obj, event) -> bool:  # noqa: N802
        if event.type() == QEvent.Paint:
            self.paints += 1
            r = event.rect()
            self.painted.append((r.x(), r.y(), r.width(), r.height()))
        return False


def labelled_frames(folder, boxes_in_frame=lambda _i: 4) -> None:
    """Frames with boxes (4 unless ``boxes_in_frame(i)`` says) and all their pairwise
    relations (4 boxes: 12 plates to lay out)."""
    boxes = [("red container", (363, 682, 593, 832)), ("orange container", (842, 766, 1072, 916)),
             ("yellow container", (1322, 681, 1552, 831)),
             ("robot manipulator", (927, 22, 1856, 223))]  # a feeding scene's layout
    for i in range(FRAMES):
        name = f"frame_{i:04d}.jpg"
        make_image(folder / name, SIZE, (90 + i * 10, 120, 150))
        ann = ImageAnnotation(filename=name, width=SIZE[0], height=SIZE[1])
        for label, (x1, y1, x2, y2) in boxes[:boxes_in_frame(i)]:
            ann.add_box(label, (x1 + i * 5, y1, x2 + i * 5, y2))
        for s, p, o in all_pair_relations(list(ann.boxes.values())):
            ann.add_relation(s, p, o)
        write_voc(ann, folder / f"frame_{i:04d}.xml")


def test_stepping_onto_a_decoded_frame_paints_the_canvas_once(make_window, tmp_path, qtbot):
    labelled_frames(tmp_path / "img")
    window = make_window(tmp_path / "img")
    counter = PaintCounter(window.view.viewport())
    shown: list[str] = []
    window.image_shown.connect(shown.append)
    # The first frame's pixels may come after the connect on a loaded machine: count from them.
    qtbot.waitUntil(lambda: not window.scene.pixmap_item.pixmap().isNull())
    shown.clear()
    for step in range(FRAMES - 1):
        window.loader.settle()  # the next frame is decoded: nothing waits for pixels
        qtbot.wait(300)  # whatever the last switch left to do is done
        assert window.loader.cached(window.files_panel.neighbour(window.current, 1)) is not None
        counter.paints, counter.painted = 0, []
        key(window, Qt.Key_D)
        qtbot.waitUntil(lambda step=step: len(shown) == step + 1)
        qtbot.wait(300)  # later paints (docks following, layout) would land in this window
        assert len(window.scene.arrows) == 12 and window.scene.layout_report.plate_rects
        assert counter.paints == 1, f"switch {step + 1}: {counter.paints} paints {counter.painted}"
