"""The scale the tool promises, in one place: what every command and the window are built to
handle, and where they refuse in one line instead of allocating without bound.

The promise: 300 boxes on a frame (89,700 ordered pairs, each with a suggested relation) are
handled everywhere in seconds. Up to MAX_PAIRWISE_BOXES boxes still work, more slowly; beyond
that, what works on every pair of boxes (suggestions, propagate, the window's G) refuses the
frame, because the relations alone would outgrow memory (3,000 boxes are 9 million).
"""

from __future__ import annotations

PROMISED_BOXES = 300
MAX_PAIRWISE_BOXES = 500  # 249,500 ordered pairs: a 35 MB annotation file when all are related
# The window's G draws each suggestion as an arrow and Enter makes each an undoable relation:
# 3,540 pairs (60 boxes) take seconds on 2 cores, 14,280 (120 boxes) half a minute. Beyond
# this the window says so up front and names the command that relates any frame it promises.
WINDOW_MAX_SUGGESTIONS = 3600
# An annotation file (VOC XML or reference JSON) larger than this is refused before it is read:
# 500 fully related boxes take about 35 MB; a corrupt or sparse file can claim gigabytes.
MAX_ANNOTATION_BYTES = 64 * 1024 * 1024
# A Visual Genome file (image_data.json, scene_graphs.json, ...): the public VG 1.4 files are
# below 1 GB each.
MAX_VG_FILE_BYTES = 1024 * 1024 * 1024


def pairwise_refusal(n_boxes: int) -> str | None:
    """Why a frame with ``n_boxes`` boxes gets no pairwise suggestions, or None when it can."""
    if n_boxes <= MAX_PAIRWISE_BOXES:
        return None
    return (f"{n_boxes:,} boxes, more than the {MAX_PAIRWISE_BOXES} for which relations are "
            f"suggested for every pair ({n_boxes * (n_boxes - 1):,} pairs); split the frame's "
            "boxes or relate them by hand")


def window_suggestion_refusal(n_boxes: int, n_pairs: int) -> str | None:
    """Why the window's G does not draw ``n_pairs`` suggestions, or None when it does."""
    if n_pairs <= WINDOW_MAX_SUGGESTIONS:
        return None
    return (f"G on {n_boxes} boxes would draw {n_pairs:,} suggested arrows, more than the "
            f"window draws at once ({WINDOW_MAX_SUGGESTIONS:,}); relate this frame with "
            "'labelimg-rel suggest IMAGE_DIR --write' and review it in the Matrix (Ctrl+M)")


def size_text(n_bytes: int) -> str:
    """A file size for a message: 3.0 GiB, 64 MiB, 256 KiB."""
    for unit, scale in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n_bytes >= scale:
            value = n_bytes / scale
            return f"{value:.1f} {unit}" if value < 10 else f"{value:.0f} {unit}"
    return f"{n_bytes} bytes"
