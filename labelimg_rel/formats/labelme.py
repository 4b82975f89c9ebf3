"""labelme's per-image JSON (``{"shapes": [...], "imagePath", "imageWidth", "imageHeight"}``),
read so a team moving from labelme keeps its boxes: rectangles become boxes; polygons, circles,
lines and points cannot be boxes without guessing, so they are counted and named, not read.
It shares the ``.json`` extension with the reference format; a JSON object with ``shapes`` is
labelme's (the reference file is a list)."""

from __future__ import annotations

import os
from collections import Counter
from typing import Any

from ..errors import AnnotationFileError, ModelError
from ..model import ImageAnnotation
from .common import check_text, coordinate, image_side, short


def is_labelme(doc: Any) -> bool:
    return isinstance(doc, dict) and "shapes" in doc


def parse_labelme(doc: Any, path: str) -> tuple[ImageAnnotation, str | None]:
    """The boxes of a parsed labelme document, and a note naming the shapes not read."""
    shapes = doc.get("shapes")
    if not isinstance(shapes, list):
        raise AnnotationFileError(path, "labelme \"shapes\" is not a list")
    image = doc.get("imagePath")
    name = os.path.basename(image.replace("\\", "/")) if isinstance(image, str) and image \
        else os.path.splitext(os.path.basename(path))[0] + ".jpg"
    ann = ImageAnnotation(filename=name, width=image_side(doc.get("imageWidth"), path,
                                                           "imageWidth"),
                          height=image_side(doc.get("imageHeight"), path, "imageHeight"))
    skipped: Counter[str] = Counter()
    for i, shape in enumerate(shapes, 1):
        if not isinstance(shape, dict) or not isinstance(shape.get("label"), str):
            raise AnnotationFileError(path, f"shape {i} is not an object with a label")
        kind = shape.get("shape_type") or "polygon"  # labelme's default
        if kind != "rectangle":
            skipped[str(kind)[:20]] += 1
            continue
        pts = shape.get("points")
        if not isinstance(pts, list) or len(pts) != 2 or not all(
                isinstance(p, list) and len(p) == 2 for p in pts):
            raise AnnotationFileError(path, f"shape {i}: a rectangle needs two [x, y] points, "
                                            f"found {short(pts)}")
        (x0, y0), (x1, y1) = ((coordinate(v, path, f"shape {i} point") for v in p) for p in pts)
        label = check_text(shape["label"].strip(), path, f"shape {i} label")
        try:
            ann.add_box(label, (min(x0, x1), min(y0, y1), max(x0, x1), max(y0, y1)))
        except ModelError as exc:
            raise AnnotationFileError(path, f"shape {i}: {exc}") from None
    note = None
    if skipped:
        what = ", ".join(f"{n} {kind}" for kind, n in sorted(skipped.items()))
        note = (f"labelme shapes that are not rectangles not read ({what}); only rectangles "
                "become boxes")
    return ann, note
