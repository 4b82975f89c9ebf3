"""Shared fixtures. Qt runs offscreen so plain `python -m pytest` works without a display."""

from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pytest  # noqa: E402
from PIL import Image  # noqa: E402

from labelimg_rel.model import ImageAnnotation  # noqa: E402


def make_image(path, size=(640, 480), colour=(90, 120, 150)) -> str:
    os.makedirs(os.path.dirname(str(path)), exist_ok=True)
    Image.new("RGB", size, colour).save(str(path))
    return str(path)


@pytest.fixture
def two_cups() -> ImageAnnotation:
    """Two boxes with the same label: the case the reference tool got wrong."""
    ann = ImageAnnotation(filename="a.jpg", width=640, height=480)
    ann.add_box("cup", (10, 10, 100, 100))
    ann.add_box("cup", (300, 10, 400, 100))
    ann.add_box("robot manipulator", (150, 200, 250, 400))
    ann.add_relation(1, "left of", 2)
    ann.add_relation(3, "below", 2)
    return ann
