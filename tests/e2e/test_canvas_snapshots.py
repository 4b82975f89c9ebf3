"""The canvas looks as it did: each scene of snapshot_scenes.py against its reference PNG, with
a tolerance that lets rendering noise pass and fails a wrong mark or a ghost (proved below).
Regenerate the references: ``python -m tests.e2e.snapshots --update``."""

import json
import os

import numpy as np
import pytest
from PyQt5.QtCore import QT_VERSION_STR
from PyQt5.QtWidgets import QGraphicsView
from snapshot_compare import (
    MAX_CLUSTER,
    PIXEL_TOL,
    compare,
    difference_image,
    load_png,
    save_png,
)
from snapshot_scenes import (
    REFS,
    SCENES,
    SIZE,
    Scenes,
    font_signature,
    meta_path,
    reference_font,
    shoot,
)
from snapshots import UPDATE_ENV

from labelimg_rel.gui.canvas.items import Plate
from labelimg_rel.gui.canvas.view import CanvasView


def _reference(name: str) -> np.ndarray:
    path = os.path.join(REFS, f"{name}.png")
    assert os.path.exists(path), f"{path} missing: python -m tests.e2e.snapshots --update"
    return load_png(path)


def _render(name: str, make_window, tmp_path) -> np.ndarray:
    return shoot(SCENES[name](Scenes(make_window, tmp_path)))


def _skip_on_another_font() -> None:
    font = reference_font()
    if font is not None and font != font_signature():
        pytest.skip(f"references drawn with {font}, this Qt renders {font_signature()}: "
                    "python -m tests.e2e.snapshots --update to compare here")


@pytest.mark.parametrize("name", sorted(SCENES))
def test_the_canvas_matches_its_reference(name, make_window, tmp_path):
    pixels = _render(name, make_window, tmp_path)
    assert pixels.shape == (SIZE[1], SIZE[0], 3)
    if os.environ.get(UPDATE_ENV):
        os.makedirs(REFS, exist_ok=True)
        save_png(pixels, os.path.join(REFS, f"{name}.png"))
        with open(meta_path(), "w", encoding="utf-8") as f:
            json.dump({"font": font_signature(), "qt": QT_VERSION_STR, "size": SIZE}, f)
        return
    _skip_on_another_font()
    reference = _reference(name)
    diff = compare(pixels, reference)
    if not diff.ok:  # what it looks like now, and where it differs (red), to look at
        save_png(pixels, str(tmp_path / f"{name}-actual.png"))
        if pixels.shape == reference.shape:
            save_png(difference_image(pixels, reference), str(tmp_path / f"{name}-diff.png"))
    assert diff.ok, (f"{name}: {diff}; see {tmp_path}/{name}-actual.png and -diff.png "
                     "(python -m tests.e2e.snapshots --update if intended)")


def test_rendering_noise_passes_the_comparison():
    reference = _reference("demo_frame")
    rng = np.random.default_rng(1)
    noisy = reference.astype(int) + rng.integers(-PIXEL_TOL // 2, PIXEL_TOL // 2 + 1,
                                                 reference.shape)
    ys, xs = rng.integers(0, SIZE[1], 150), rng.integers(0, SIZE[0], 150)
    noisy[ys, xs] = 255 - noisy[ys, xs]  # scattered antialiasing flips
    assert compare(np.clip(noisy, 0, 255).astype(np.uint8), reference).ok


def test_a_wrong_arrowhead_fails_the_comparison(make_window, tmp_path, monkeypatch):
    _skip_on_another_font()
    right = Plate._mark

    def reversed_mark(self):
        if self.text() != "above":
            return right(self)
        self.angle += np.pi  # one plate of twelve points the wrong way
        try:
            self._glyph = None
            return right(self)
        finally:
            self.angle -= np.pi
            self._glyph = None

    monkeypatch.setattr(Plate, "_mark", reversed_mark)
    diff = compare(_render("demo_frame", make_window, tmp_path), _reference("demo_frame"))
    assert not diff.ok and diff.cluster > MAX_CLUSTER, str(diff)
    assert diff.fraction < 0.001  # caught by the cluster, not by the count


def test_a_ghost_info_box_fails_the_comparison(make_window, tmp_path, monkeypatch):
    _skip_on_another_font()

    def plain_scroll(self, dx, dy):  # the fix undone: Qt scrolls the pixels, box and all
        QGraphicsView.scrollContentsBy(self, dx, dy)

    monkeypatch.setattr(CanvasView, "scrollContentsBy", plain_scroll)
    diff = compare(_render("panned", make_window, tmp_path), _reference("panned"))
    assert not diff.ok, str(diff)
