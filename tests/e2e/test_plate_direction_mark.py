"""The direction mark on a predicate plate reads along its arrow at every angle and zoom.

Read from the screen's pixels as a person reads them: the mark's ink has a clear long axis (it
is elongated, by its second moments) along the arrow, and more ink at the end the arrow points
to (where the head's barbs meet the shaft). The small filled triangle the plates had fails: a
triangle this size is nearly as wide as long, so on diagonals it reads as a down or left
pointer ("▼ left of" on an up-right arrow).
"""

import math

import numpy as np
import pytest
from conftest import make_image
from gui_helpers import on_screen
from PyQt5.QtCore import QPoint
from PyQt5.QtTest import QTest

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.canvas.items import ARROW_GLYPH_PX
from labelimg_rel.model import ImageAnnotation

ANGLES = range(0, 360, 30)


def _mark_reading(window, rid: int) -> tuple[float, float, float]:
    """(axis angle in degrees, elongation, ink shift towards the arrow's head in px) of the
    mark on relation ``rid``'s plate, as shown on the screen."""
    arrow = window.scene.arrows[rid]
    window.scene.ensure_layout()
    vp = window.view.viewport()
    pixels = on_screen(vp).min(axis=2).astype(float)  # white ink; plates dark or saturated
    at = window.view.mapFromScene(arrow.tag.pos)
    r = arrow.tag.rect
    x0, y0 = at.x() + int(r.left()) + 2, at.y() + int(r.top()) + 2  # inside the border
    crop = pixels[y0:y0 + int(r.height()) - 4, x0:x0 + ARROW_GLYPH_PX]
    ink = np.clip((crop - 110.0) / 145.0, 0.0, 1.0)
    ys, xs = np.nonzero(ink)
    w = ink[ys, xs]
    cx, cy = np.average(xs, weights=w), np.average(ys, weights=w)
    cov = np.cov(np.stack([xs - cx, ys - cy]), aweights=w)
    values, vectors = np.linalg.eigh(cov)
    major = vectors[:, 1]
    a = math.atan2(arrow.line().dy(), arrow.line().dx())
    u = np.array([math.cos(a), math.sin(a)])
    along = (xs - cx) * u[0] + (ys - cy) * u[1]
    shift = -(along.max() + along.min()) / 2  # centroid relative to the mark's middle
    axis = math.degrees(math.atan2(major[1], major[0]))
    return axis, math.sqrt(values[1] / max(values[0], 1e-9)), shift


@pytest.mark.parametrize("zoom", [0.6, 1.0, 2.5])
def test_the_plate_mark_points_along_its_arrow_at_every_angle(make_window, tmp_path, zoom):
    make_image(tmp_path / "img" / "a.png", (900, 900), (200, 205, 210))
    ann = ImageAnnotation(filename="a.png", width=900, height=900)
    for k, deg in enumerate(ANGLES):
        a = math.radians(deg)
        cx, cy = 450 + 300 * math.cos(a), 450 + 300 * math.sin(a)
        ann.add_box(f"box {k}", (int(cx) - 12, int(cy) - 12, int(cx) + 12, int(cy) + 12))
    hub = ann.add_box("hub", (440, 440, 460, 460))
    for k, _deg in enumerate(ANGLES):
        ann.add_relation(hub.id, "near", k + 1)  # one arrow out of the hub at each angle
    write_voc(ann, tmp_path / "img" / "a.xml")
    window = make_window(tmp_path / "img")
    window.view.zoom_by(zoom)
    vp = window.view.viewport()
    for rid, deg in zip(window.doc.ann.relations, ANGLES, strict=True):
        arrow = window.scene.arrows[rid]
        window.view.centerOn(arrow.tag.pos)
        text = QPoint(int(arrow.tag.rect.right()) - 4, 0)
        QTest.mouseMove(vp, window.view.mapFromScene(arrow.tag.pos) + text)  # none dimmed
        assert window.scene.focus_box is None
        axis, elongation, shift = _mark_reading(window, rid)
        off = abs((axis - deg + 90) % 180 - 90)
        assert off <= 15, f"{deg}°: the mark's axis is at {axis:.0f}°"
        assert elongation >= 1.8, f"{deg}°: the mark is a blob ({elongation:.2f})"
        assert shift > 0.3, f"{deg}°: the mark is heavier at its tail ({shift:.2f} px)"
