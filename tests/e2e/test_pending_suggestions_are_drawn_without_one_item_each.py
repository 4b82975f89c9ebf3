"""G draws its suggestions from the arrow layer, one dashed arrow each, without a canvas item
per suggestion: on 30 boxes the 870 items took most of the key to build and the scene index
most of the next edit to update. They still show dashed, in the suggestion colour."""

from dense_helpers import write_grid
from gui_helpers import key, on_screen, to_view
from PyQt5.QtCore import Qt

from labelimg_rel.gui.canvas.arrows import PENDING, RelationItem


def _green(rgb) -> bool:
    r, g, b = (int(v) for v in rgb)
    return abs(r - PENDING.red()) < 40 and abs(g - PENDING.green()) < 40 \
        and abs(b - PENDING.blue()) < 40


def test_pending_suggestions_are_drawn_without_one_item_each(make_window, tmp_path):
    write_grid(tmp_path / "img", 12)
    window = make_window(tmp_path / "img")
    scene = window.scene
    items_before = len(scene.items())
    key(window, Qt.Key_G)
    pending = scene.pending_items
    assert len(pending) == len(window.suggestions) == 12 * 11
    assert not [i for i in scene.items() if isinstance(i, RelationItem)]
    assert len(scene.items()) == items_before  # not one item more
    pixels = on_screen(window.view.viewport())
    h, w, _ = pixels.shape
    seen_dashed = 0
    for arrow in list(pending.values())[:20]:
        line = arrow.line()
        samples = []
        for k in range(10, 60):  # the middle half of the arrow, away from plates' homes
            p = to_view(window, *_at(line, 0.45 + k / 200))
            if 0 <= p.x() < w and 0 <= p.y() < h:
                samples.append(_green(pixels[p.y(), p.x()]))
        if any(samples) and not all(samples):
            seen_dashed += 1
    assert seen_dashed >= 5  # drawn, in the suggestion colour, with gaps: dashed


def _at(line, t: float) -> tuple[float, float]:
    p = line.pointAt(min(t, 0.95))
    return p.x(), p.y()
