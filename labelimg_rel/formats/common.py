"""Helpers every format reader shares: reading a file, checking a number."""

from __future__ import annotations

import math
import os

from ..errors import AnnotationFileError


def read_file_bytes(path: str | os.PathLike[str]) -> bytes:
    path = os.fspath(path)
    if os.path.isdir(path):
        raise AnnotationFileError(path, "is a directory, expected a file")
    try:
        with open(path, "rb") as fh:
            return fh.read()
    except OSError as exc:
        raise AnnotationFileError(path, f"cannot read: {exc.strerror or exc}") from exc


def finite_number(raw: object, path: str, what: str) -> float:
    """A finite float from text or a JSON number; booleans and NaN/inf are refused."""
    if isinstance(raw, bool) or not isinstance(raw, (int, float, str)):
        raise AnnotationFileError(path, f"{what} is not a number: {raw!r}")
    try:
        value = float(raw)
    except ValueError:
        raise AnnotationFileError(path, f"{what} is not a number: {raw!r}") from None
    if not math.isfinite(value):
        raise AnnotationFileError(path, f"{what} is not finite: {raw!r}")
    return value
