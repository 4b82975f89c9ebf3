"""The project's error types: one for edits the model refuses, one for files we cannot read."""

from __future__ import annotations

import os


class ModelError(ValueError):
    """An edit that would make an annotation invalid (missing box, self relation, duplicate).

    ``kind`` names the rule ("missing_box", "self_relation", "duplicate", "invalid") so review
    tools can sort problems without parsing messages.
    """

    def __init__(self, message: str, kind: str = "invalid") -> None:
        super().__init__(message)
        self.kind = kind


class AnnotationFileError(Exception):
    """A file that cannot be read or written; carries the path so every message names it."""

    def __init__(self, path: str | os.PathLike[str], reason: str) -> None:
        self.path = os.fspath(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


class RefusedError(AnnotationFileError):
    """A write we will not do (it would replace or delete what the user did not ask us to)."""


class NoEntryError(AnnotationFileError):
    """A reference JSON file holds no entry for this image (only other images'): the image has
    no annotation there. ``entries`` names the images it does hold."""

    def __init__(self, path: str | os.PathLike[str], reason: str, entries: list[str]) -> None:
        super().__init__(path, reason)
        self.entries = entries


class ConflictError(AnnotationFileError):
    """The file changed on disk since it was opened: saving would lose someone else's edits."""


class ChoiceNeeded(AnnotationFileError):
    """The file holds several candidates (bag topics, tf child frames) and none was named:
    the CLI prints the reason, the window offers ``choices`` for the ``option``."""

    def __init__(self, path: str | os.PathLike[str], reason: str, option: str,
                 choices: list[str], tree: dict[str, str] | None = None) -> None:
        super().__init__(path, reason)
        self.option = option
        self.choices = choices
        self.tree = tree or {}  # for tf frames: child -> parent, so a picker can show the tree


def not_a_folder(path: str) -> str:
    """Why ``path`` is no folder, in the words the CLI and the window both use (the window
    said "is not a folder" of a typo the CLI called "no such folder")."""
    if not os.path.lexists(path):
        return "no such folder"
    if os.path.exists(path) and not os.path.isdir(path):
        return "is a file, expected a folder"
    return "is not a folder"
