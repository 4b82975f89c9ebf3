"""Image file facts that need no decoding: which files are images, and their pixel size.

The size comes from the header, and a header claiming more than MAX_IMAGE_PIXELS is refused
before anything is decoded: a 100 kB file can claim 10^10 pixels (a decompression bomb).
"""

from __future__ import annotations

import os
import stat
import warnings
from collections.abc import Iterator
from contextlib import contextmanager

from PIL import Image, UnidentifiedImageError

from .errors import AnnotationFileError

IMAGE_EXTENSIONS = frozenset({".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff"})
# 16k x 16k, about 1 GB decoded as RGBA: far above any robot camera, far below a bomb.
MAX_IMAGE_PIXELS = 16_384 * 16_384
# Pillow's own guard (89 M pixels, an error at twice that) is below ours: a 16000 x 16000 frame
# that our check accepts would fail inside Pillow. Ours decides, before anything is decoded.
Image.MAX_IMAGE_PIXELS = MAX_IMAGE_PIXELS


def is_image_name(name: str) -> bool:
    return os.path.splitext(name)[1].lower() in IMAGE_EXTENSIONS


def check_pixels(path: str, width: int, height: int) -> None:
    """Refuse a size that could not be decoded within memory (checked before decoding)."""
    if width * height > MAX_IMAGE_PIXELS:
        raise AnnotationFileError(path, f"image header claims {width}x{height} pixels, more "
                                        f"than the {MAX_IMAGE_PIXELS:,} allowed (a corrupt file "
                                        "or a decompression bomb)")


def image_size(path: str | os.PathLike[str]) -> tuple[int, int]:
    """(width, height) from the header only; Pillow opens lazily and reads no pixels here."""
    path = os.fspath(path)
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO would block the open
            raise AnnotationFileError(path, "cannot read image header: not a regular file")
        with warnings.catch_warnings():
            # Our own limit below decides; Pillow's bomb warning must not reach stderr.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as img:
                width, height = img.size
    except Image.DecompressionBombError as exc:
        raise AnnotationFileError(path, "image header claims too many pixels (a corrupt file "
                                        "or a decompression bomb)") from exc
    except (OSError, UnidentifiedImageError, ValueError, SyntaxError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise AnnotationFileError(path, f"cannot read image header: {reason}") from exc
    check_pixels(path, width, height)
    return width, height


@contextmanager
def open_image(path: str | os.PathLike[str]) -> Iterator[Image.Image]:
    """The image opened lazily with its size checked against our limit, for a decode that
    follows; any failure to open or decode inside the block (truncated, corrupt, a bomb) is
    one AnnotationFileError naming the file."""
    path = os.fspath(path)
    image_size(path)  # a FIFO, a bad header or a bomb is refused before Pillow decodes
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            with Image.open(path) as img:
                yield img
    except Image.DecompressionBombError as exc:
        raise AnnotationFileError(path, "image claims too many pixels (a corrupt file or a "
                                        "decompression bomb)") from exc
    except (OSError, UnidentifiedImageError, ValueError, SyntaxError, EOFError) as exc:
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise AnnotationFileError(path, f"image does not decode: {reason}") from exc
