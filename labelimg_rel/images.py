"""Image file facts that need no decoding: which files are images, and their pixel size."""

from __future__ import annotations

import os

from PIL import Image, UnidentifiedImageError

from .errors import AnnotationFileError

IMAGE_EXTENSIONS = frozenset({".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff"})


def is_image_name(name: str) -> bool:
    return os.path.splitext(name)[1].lower() in IMAGE_EXTENSIONS


def image_size(path: str | os.PathLike[str]) -> tuple[int, int]:
    """(width, height) from the header only; Pillow opens lazily and reads no pixels here."""
    path = os.fspath(path)
    try:
        with Image.open(path) as img:
            return img.size
    except (OSError, UnidentifiedImageError, ValueError) as exc:
        raise AnnotationFileError(path, f"cannot read image header: {exc}") from exc
