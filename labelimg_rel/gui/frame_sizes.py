"""The sizes a frame is decoded or scaled to for the canvas: the first decode's reduction
(a JPEG's DCT scale) and the prefetched frame scaled to the view's zoom. Pure arithmetic on
QSize, shared by the loader (image_loader.py) and the window that asks it."""

from __future__ import annotations

from PyQt5.QtCore import QSize

# Below this a full decode takes a few milliseconds: a preview would only add work.
PREVIEW_MIN_PIXELS = 1_000_000
# A preview is on screen for a few tens of ms; 3/4 of the screen's pixel density is not told
# apart from the sharp image in that time, and it lets a fit-to-window view take the 1/2 decode.
PREVIEW_DENSITY = 0.75
# Scale equality of a pre-scaled frame and the view's zoom (both come from the same float).
SCALE_TOLERANCE = 1e-9


def prescaled_size(full: QSize, scale: float | None) -> QSize | None:
    """The size a prefetched frame of ``full`` is also scaled to for a view at ``scale`` device
    pixels per image pixel, or None: drawing a 2-megapixel image smoothly into the canvas cost
    the GUI thread ~6 ms on the first paint of each frame, a blit of a ready one ~0.3 ms. Only
    big images shrunk on screen (a small one draws fast, a zoomed-in one needs every pixel)."""
    if scale is None or not full.isValid() or scale >= 1.0 \
            or full.width() * full.height() < PREVIEW_MIN_PIXELS:
        return None
    size = view_target(full, scale)
    return size if size.width() > 0 and size.height() > 0 else None


def preview_size(full: QSize, target: QSize | None) -> QSize | None:
    """The smallest power-of-two reduction of ``full`` (1/2, 1/4, 1/8: what a JPEG decodes to
    in its DCT) still showing ``target`` (the image's size on screen, device pixels) at
    PREVIEW_DENSITY or better; None when only the full image will do."""
    if target is None or not target.isValid() or not full.isValid() \
            or full.width() * full.height() < PREVIEW_MIN_PIXELS:
        return None
    best = None
    for k in (1, 2, 3):
        # Floor, so Qt's integer scale_denom (width // scaled width) comes out as 2 ** k.
        w, h = full.width() >> k, full.height() >> k
        if w < target.width() * PREVIEW_DENSITY or h < target.height() * PREVIEW_DENSITY:
            break
        best = QSize(w, h)
    return best


def view_target(image_size: QSize, scale: float) -> QSize:
    """The size an image of ``image_size`` covers on screen at ``scale`` device pixels per image
    pixel (the view's zoom times the device pixel ratio), for ``request(target=)``."""
    return QSize(max(1, round(image_size.width() * scale)),
                 max(1, round(image_size.height() * scale)))
