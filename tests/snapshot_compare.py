"""Pixel comparison for canvas snapshots, tolerant of rendering noise but not of wrong marks.

Two renders of one scene on one machine image match exactly; across JPEG decoders (Pillow or
simplejpeg) and antialiasing they differ by a few levels, and text edges by a scattered pixel
here and there. A regression is different in kind: a wrong arrowhead, a ghost info box, a
missing plate change a compact group of pixels a lot. So a pixel "differs" when a channel is
off by more than PIXEL_TOL, and two renders match when few pixels differ overall
(MAX_FRACTION) and no WINDOW x WINDOW square holds more than MAX_CLUSTER of them.
"""

from __future__ import annotations

import io
from dataclasses import dataclass

import numpy as np
from PIL import Image

from labelimg_rel.atomic import atomic_write_bytes

PIXEL_TOL = 40  # channel levels
MAX_FRACTION = 0.001  # 0.1 % of the pixels
WINDOW, MAX_CLUSTER = 8, 10  # at most 10 differing pixels in any 8x8 square


@dataclass
class Difference:
    differing: int  # pixels beyond PIXEL_TOL
    fraction: float
    cluster: int  # the most differing pixels found in one WINDOW x WINDOW square
    where: tuple[int, int] | None  # (x, y) of that square's top-left corner
    same_size: bool = True

    @property
    def ok(self) -> bool:
        return self.same_size and self.fraction <= MAX_FRACTION and self.cluster <= MAX_CLUSTER

    def __str__(self) -> str:
        if not self.same_size:
            return "sizes differ"
        return (f"{self.differing} pixels differ ({self.fraction:.3%}, at most "
                f"{MAX_FRACTION:.1%}); {self.cluster} in the {WINDOW}x{WINDOW} square at "
                f"{self.where} (at most {MAX_CLUSTER})")


def compare(actual: np.ndarray, reference: np.ndarray) -> Difference:
    """How (h, w, 3) uint8 ``actual`` differs from ``reference``."""
    if actual.shape != reference.shape:
        return Difference(0, 1.0, 0, None, same_size=False)
    off = np.abs(actual.astype(np.int16) - reference.astype(np.int16)).max(axis=2) > PIXEL_TOL
    count = int(off.sum())
    if count == 0:
        return Difference(0, 0.0, 0, None)
    table = np.pad(off.astype(np.int32).cumsum(0).cumsum(1), ((1, 0), (1, 0)))
    k = WINDOW
    squares = table[k:, k:] - table[:-k, k:] - table[k:, :-k] + table[:-k, :-k]
    y, x = np.unravel_index(int(squares.argmax()), squares.shape)
    return Difference(count, count / off.size, int(squares[y, x]), (int(x), int(y)))


def difference_image(actual: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """The reference, faded, with the pixels that differ beyond PIXEL_TOL in red."""
    off = np.abs(actual.astype(np.int16) - reference.astype(np.int16)).max(axis=2) > PIXEL_TOL
    out = (reference.astype(np.uint16) // 3 + 150).astype(np.uint8)
    out[off] = (255, 0, 0)
    return out


def load_png(path: str) -> np.ndarray:
    with Image.open(path) as image:
        return np.asarray(image.convert("RGB")).copy()


def save_png(pixels: np.ndarray, path: str) -> None:
    out = io.BytesIO()
    Image.fromarray(pixels).save(out, format="PNG", optimize=True)
    atomic_write_bytes(path, out.getvalue())
