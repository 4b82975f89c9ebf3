"""Where packaged data lives (next to the code, installed or run from a checkout), and the
label files the user names: a missing or unreadable one is the project's error, never a
traceback."""

from __future__ import annotations

from pathlib import Path

from .errors import AnnotationFileError
from .model import LabelSet

_PKG = Path(__file__).resolve().parent


def _first_existing(*candidates: Path) -> Path:
    for cand in candidates:
        if cand.exists():
            return cand
    return candidates[0]


def data_dir() -> Path:
    # Installed: labelimg_rel/data. Checkout or editable install: <repo>/data.
    return _first_existing(_PKG / "data", _PKG.parent / "data")


def default_classes_file() -> Path:
    return data_dir() / "predefined_classes.txt"


def default_predicates_file() -> Path:
    return data_dir() / "predefined_predicates.txt"


def default_inverses_file() -> Path:
    return data_dir() / "predicate_inverses.txt"


def read_label_file(path: str) -> list[str]:
    """One label per line; blank lines and ``#`` comments skipped, order kept, repeats dropped.
    Raises OSError/UnicodeDecodeError (``load_label_set`` names the file)."""
    out: list[str] = []
    with open(path, encoding="utf-8") as fh:
        for line in fh:
            text = line.strip()
            if text and not text.startswith("#") and text not in out:
                out.append(text)
    return out


def read_inverse_file(path: str) -> dict[str, str]:
    """``a | b`` lines -> {a: b, b: a}. See data/predicate_inverses.txt for the syntax; a bad
    line is the project's error, naming the file and line."""
    out: dict[str, str] = {}
    with open(path, encoding="utf-8") as fh:
        for line_no, line in enumerate(fh, 1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            parts = [p.strip() for p in text.split("|")]
            if len(parts) != 2 or not all(parts):
                raise AnnotationFileError(path, f"inverse file line {line_no}: expected "
                                                f"'predicate | inverse', got {text!r}")
            out[parts[0]], out[parts[1]] = parts[1], parts[0]
    return out


def _read(reader, path: str, what: str):  # noqa: ANN001, ANN202 - one of the two readers
    if Path(path).is_dir():
        raise AnnotationFileError(path, f"{what} is a folder, expected a file")
    try:
        return reader(path)
    except FileNotFoundError:
        raise AnnotationFileError(path, f"{what}: no such file") from None
    except OSError as exc:
        raise AnnotationFileError(path, f"{what}: cannot read: {exc.strerror or exc}") from exc
    except UnicodeDecodeError:
        raise AnnotationFileError(path, f"{what} is not UTF-8 text") from None


def load_label_set(classes_file: str | None = None, predicates_file: str | None = None,
                   inverses_file: str | None = None) -> LabelSet:
    """The label lists; inverse pairs from ``inverses_file`` or, for the default predicates, the
    packaged pairs (a custom predicate set without an inverses file has none)."""
    inv_path = inverses_file or (default_inverses_file() if predicates_file is None else None)
    return LabelSet(
        classes=_read(read_label_file, str(classes_file or default_classes_file()),
                      "class file"),
        predicates=_read(read_label_file, str(predicates_file or default_predicates_file()),
                         "predicate file"),
        inverses=_read(read_inverse_file, str(inv_path), "inverse file") if inv_path else {},
    )
