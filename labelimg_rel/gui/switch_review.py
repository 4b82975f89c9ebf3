"""The open image's review, run once per switch.

A new image is reviewed as soon as it is loaded (its arrows take the warning colour of the
issues they are in, in the first frame), and the docks follow after that frame (the Issues
list, the matrix, the file list's counts). Both want the same issues of the same annotation:
the second asks here and gets the first's result, unless anything changed in between (an edit,
an undo, another geometry or robot pose setting, a label met).
"""

from __future__ import annotations

from .. import review as review_module
from ..model import ImageAnnotation, LabelSet
from ..review import Issue
from .document import AnnotationDocument

_Key = tuple[int, int, bool, tuple[float, float] | None, int, int]


class SwitchReview:
    """``issues(ann, ..., keep=True)`` reviews and keeps the result for one later call with
    the same inputs; every other call reviews (``runs`` counts the reviews actually run)."""

    def __init__(self, doc: AnnotationDocument, labels: LabelSet) -> None:
        self.labels = labels
        self.runs = 0
        self._edits = 0  # bumped by every command step, undo and redo
        self._kept: tuple[_Key, list[Issue]] | None = None
        doc.changed.connect(self._edited)
        doc.edited.connect(self._edited)

    def _edited(self, *_args: object) -> None:
        self._edits += 1
        self._kept = None

    def issues(self, ann: ImageAnnotation, geometry: bool,
               effector: tuple[float, float] | None, keep: bool = False) -> list[Issue]:
        key = (id(ann), self._edits, geometry, effector, len(self.labels.classes),
               len(self.labels.predicates))
        kept, self._kept = self._kept, None
        if kept is not None and kept[0] == key and not keep:
            return kept[1]
        self.runs += 1
        issues = review_module.review(ann, self.labels, geometry=geometry, effector=effector)
        if keep:
            self._kept = (key, issues)
        return issues
