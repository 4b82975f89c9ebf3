"""Carry a labelled frame's boxes to the next frames of a sequence (3DRF-Pos-style video: the
containers barely move, only the arm does), so an annotator confirms instead of redrawing.

Containers keep their boxes, optionally refined by normalised cross-correlation on a downscaled
grey image (the template always comes from the human-labelled frame, so errors do not
accumulate; the search starts where the previous frame found it, so slow drift is followed). The
robot box follows the projected end effector when the caller can project it (poses + camera): its
edge on the end effector's side moves with it, the base's edge stays (effector.follow_effector).
Relations come from the geometric suggester, with the robot at its end effector when that is
known, or are copied from the source frame.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass, field

import numpy as np

from .dataset import PROPAGATED_TAG, Dataset
from .effector import EffectorPixel, follow_effector, suggest_with_effector
from .errors import AnnotationFileError
from .images import open_image
from .limits import pairwise_refusal
from .model import ImageAnnotation, LabelSet

NOTE_TAG = PROPAGATED_TAG
MIN_NCC = 0.6  # below this the match is poor: the box stays and is flagged
WORK_SIDE = 480  # long side of the grey image the matching runs on
SEARCH_FRACTION = 0.05  # search radius as a fraction of the long side
_NOTE = re.compile(rf"<{NOTE_TAG}\b[^>]*>(.*?)</{NOTE_TAG}>", re.S)



@dataclass
class Carried:
    ann: ImageAnnotation
    source: str
    flagged: list[int] = field(default_factory=list)  # box ids whose image match was poor
    moved_robot: bool = False


def propagated_note(ann: ImageAnnotation) -> str | None:
    """The source frame named in a propagated file's note, or None for a human-made file."""
    for xml in ann.extra_xml:
        m = _NOTE.search(xml)
        if m:
            return html.unescape(m.group(1)).strip()
    return None


def is_source(ann: ImageAnnotation | None) -> bool:
    """A frame to carry from: it has boxes and a human made or verified it."""
    return ann is not None and bool(ann.boxes) and (ann.verified or propagated_note(ann) is None)


def _grey(path: str) -> tuple[np.ndarray, float]:
    """A small grey image and its scale (small px per image px); AnnotationFileError naming
    the file when it does not decode."""
    with open_image(path) as img:
        long_side = max(img.size)
        img.draft("L", (WORK_SIDE, WORK_SIDE))  # JPEG: a DCT-scaled decode, much faster
        grey = img.convert("L")
    if max(grey.size) > WORK_SIDE:
        grey.thumbnail((WORK_SIDE, WORK_SIDE))
    return np.asarray(grey, dtype=np.float32), max(grey.size) / long_side


def ncc_search(template: np.ndarray, image: np.ndarray, centre: tuple[int, int], radius: int
               ) -> tuple[tuple[int, int], float]:
    """Best top-left position of ``template`` in ``image`` within ``radius`` of ``centre``
    (top-left coordinates), and its normalised cross-correlation (-1..1)."""
    th, tw = template.shape
    x0, y0 = centre
    xs = range(max(0, x0 - radius), min(image.shape[1] - tw, x0 + radius) + 1)
    ys = range(max(0, y0 - radius), min(image.shape[0] - th, y0 + radius) + 1)
    if not xs or not ys:
        return centre, -1.0
    region = image[ys.start:ys.stop - 1 + th, xs.start:xs.stop - 1 + tw].astype(np.float64)
    t = template.astype(np.float64) - template.mean()
    tn = float(np.sqrt((t * t).sum()))
    if tn == 0:
        return centre, -1.0
    # Correlation by FFT and window sums by integral images: O(area log area), not O(area^2).
    shape = (region.shape[0] + th, region.shape[1] + tw)
    corr = np.fft.irfft2(np.fft.rfft2(region, shape) * np.conj(np.fft.rfft2(t, shape)), shape)
    num = corr[:len(ys), :len(xs)]
    n = th * tw
    s1, s2 = _window_sums(region, th, tw), _window_sums(region * region, th, tw)
    var = np.maximum(s2 - s1 * s1 / n, 0.0)
    den = np.sqrt(var) * tn
    score = np.where(den > 1e-9, num / np.where(den > 1e-9, den, 1.0), -1.0)
    iy, ix = np.unravel_index(int(np.argmax(score)), score.shape)
    return (xs.start + int(ix), ys.start + int(iy)), float(score[iy, ix])


def _window_sums(a: np.ndarray, h: int, w: int) -> np.ndarray:
    """Sum of every h x w window (top-left indexed) from an integral image."""
    ii = np.pad(a, ((1, 0), (1, 0))).cumsum(0).cumsum(1)
    return ii[h:, w:] - ii[:-h, w:] - ii[h:, :-w] + ii[:-h, :-w]


class _Matcher:
    """Templates cut once from the source frame; positions tracked frame to frame."""

    def __init__(self, source_path: str, source: ImageAnnotation, skip: set[int]) -> None:
        grey, self.scale = _grey(source_path)
        self.templates: dict[int, np.ndarray] = {}
        self.pos: dict[int, tuple[int, int]] = {}
        for box in source.boxes.values():
            if box.id in skip:
                continue
            x1, y1, x2, y2 = (int(round(v * self.scale)) for v in box.rect)
            if x2 - x1 >= 4 and y2 - y1 >= 4:
                self.templates[box.id] = grey[y1:y2, x1:x2].copy()
                self.pos[box.id] = (x1, y1)
        self.origin = dict(self.pos)
        self.radius = max(2, int(round(max(grey.shape) * SEARCH_FRACTION)))

    def match(self, path: str) -> dict[int, tuple[float, float] | None]:
        """Image-pixel shift per box since the source frame, or None where the match is poor."""
        grey, _ = _grey(path)
        out: dict[int, tuple[float, float] | None] = {}
        for bid, template in self.templates.items():
            found, score = ncc_search(template, grey, self.pos[bid], self.radius)
            if score < MIN_NCC:
                out[bid] = None
                continue
            self.pos[bid] = found
            out[bid] = ((found[0] - self.origin[bid][0]) / self.scale,
                        (found[1] - self.origin[bid][1]) / self.scale)
        return out


def _shift_box(ann: ImageAnnotation, bid: int, dx: float, dy: float) -> None:
    """Move a box by (dx, dy), keeping its size and keeping it inside the image."""
    box = ann.boxes[bid]
    dx = min(max(dx, -box.xmin), ann.width - box.xmax)
    dy = min(max(dy, -box.ymin), ann.height - box.ymax)
    ann.set_box_rect(bid, (box.xmin + dx, box.ymin + dy, box.xmax + dx, box.ymax + dy))


def carry(source: ImageAnnotation, source_name: str, target: ImageAnnotation,
          target_name: str, robot_label: str, effector_px: EffectorPixel | None = None,
          shifts: dict[int, tuple[float, float] | None] | None = None,
          relations: str = "suggest", labels: LabelSet | None = None) -> Carried:
    """``target`` (an empty annotation of the new frame) filled from ``source``; suggested
    predicates are spelled as in ``labels`` (default: the built-in set)."""
    out = Carried(target, source_name)
    for box in source.boxes.values():
        target.add_box(box.label, box.rect)  # ids follow the source order, so they match
    robot = next((b.id for b in target.boxes.values() if b.label == robot_label), None)
    here = effector_px(target_name) if effector_px is not None and robot is not None else None
    there = effector_px(source_name) if effector_px is not None and here is not None else None
    if robot is not None and here is not None and there is not None:
        target.set_box_rect(robot, follow_effector(target.boxes[robot].rect, there, here,
                                                   target.width, target.height))
        out.moved_robot = True
    for bid, shift in (shifts or {}).items():
        if shift is None:
            out.flagged.append(bid)
        elif bid in target.boxes and bid != robot:
            _shift_box(target, bid, *shift)
    if relations == "copy":
        for rel in source.relations.values():
            target.add_relation(rel.subject_id, rel.predicate, rel.object_id)
    for s, pred, o in suggest_with_effector(target, robot_label, here, labels):
        target.add_relation(s, pred, o)
    flagged = f' flagged_boxes="{",".join(map(str, out.flagged))}"' if out.flagged else ""
    target.extra_xml.append(f"<{NOTE_TAG}{flagged}>{html.escape(source_name)}</{NOTE_TAG}>")
    target.verified = False
    return out


@dataclass
class PropagateReport:
    filled: list[Carried] = field(default_factory=list)
    skipped_existing: int = 0
    before_first: int = 0
    unreadable: list[str] = field(default_factory=list)

    @property
    def flagged_boxes(self) -> int:
        return sum(len(c.flagged) for c in self.filled)


def propagate(dataset: Dataset, robot_label: str = "robot manipulator",
              effector_px: EffectorPixel | None = None, refine: bool = False,
              until: str | None = None, relations: str = "suggest", write: bool = True,
              labels: LabelSet | None = None) -> PropagateReport:
    """Fill every frame without an annotation file that comes after a labelled frame. Frames
    with any file are never touched; written frames are unverified and carry a note. A frame
    that cannot be filled (its image does not decode, the source's does not, too many boxes
    for pairwise suggestions) is listed in ``unreadable`` and the run goes on, so a re-run
    fills the same frames and skips the same ones."""
    report = PropagateReport()
    source: tuple[str, ImageAnnotation] | None = None
    matcher: _Matcher | AnnotationFileError | None = None
    for name in dataset.images:
        try:
            ann, path = dataset.load(name)
        except AnnotationFileError as exc:
            report.unreadable.append(str(exc))
            continue
        if path is not None:
            report.skipped_existing += 1
            if ann is not None and is_source(ann):
                source, matcher = (name, ann), None
        elif source is None:
            report.before_first += 1
        else:
            if refine and matcher is None:
                matcher = _matcher(dataset, source, robot_label)
            try:
                carried = _fill(dataset, name, source, matcher, robot_label, effector_px,
                                relations, labels)
                if write:
                    dataset.save(name, carried.ann)
            except AnnotationFileError as exc:
                report.unreadable.append(f"{exc} (frame {name} not filled)")
            else:
                report.filled.append(carried)
        if until is not None and name == until:
            break
    return report


def _matcher(dataset: Dataset, source: tuple[str, ImageAnnotation], robot_label: str
             ) -> _Matcher | AnnotationFileError:
    """The source frame's templates, or the reason its image cannot give any."""
    robot_ids = {b.id for b in source[1].boxes.values() if b.label == robot_label}
    try:
        return _Matcher(dataset.image_path(source[0]), source[1], robot_ids)
    except AnnotationFileError as exc:
        return exc


def _fill(dataset: Dataset, name: str, source: tuple[str, ImageAnnotation],
          matcher: _Matcher | AnnotationFileError | None, robot_label: str,
          effector_px: EffectorPixel | None, relations: str, labels: LabelSet | None
          ) -> Carried:
    """One frame carried from ``source``; AnnotationFileError (naming the file) when it
    cannot be."""
    too_many = pairwise_refusal(len(source[1].boxes))
    if too_many is not None:
        raise AnnotationFileError(dataset.image_path(source[0]), too_many)
    if isinstance(matcher, AnnotationFileError):
        raise AnnotationFileError(matcher.path, f"{matcher.reason}; the source frame's "
                                                "boxes cannot be followed (--refine)")
    target = dataset.new_annotation(name)  # the header's size: a bomb is refused here
    shifts = matcher.match(dataset.image_path(name)) if matcher is not None else None
    return carry(source[1], source[0], target, name, robot_label, effector_px, shifts,
                 relations, labels)
