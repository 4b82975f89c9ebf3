"""Where packaged data lives: next to the code, whether installed or run from a checkout."""

from __future__ import annotations

from pathlib import Path

from .model import LabelSet, read_label_file

_PKG = Path(__file__).resolve().parent


def _first_existing(*candidates: Path) -> Path:
    for cand in candidates:
        if cand.exists():
            return cand
    return candidates[0]


def data_dir() -> Path:
    # Installed: labelimg_rel/data. Checkout or editable install: <repo>/data.
    return _first_existing(_PKG / "data", _PKG.parent / "data")


def resources_dir() -> Path:
    return _first_existing(_PKG / "resources", _PKG.parent / "resources")


def default_classes_file() -> Path:
    return data_dir() / "predefined_classes.txt"


def default_predicates_file() -> Path:
    return data_dir() / "predefined_predicates.txt"


def load_label_set(classes_file: str | None = None, predicates_file: str | None = None) -> LabelSet:
    return LabelSet(
        classes=read_label_file(str(classes_file or default_classes_file())),
        predicates=read_label_file(str(predicates_file or default_predicates_file())),
    )
