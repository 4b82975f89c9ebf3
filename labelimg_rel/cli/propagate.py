"""``labelimg-rel propagate``: fill the unlabelled frames of a sequence from the nearest earlier
labelled frame (exit 1 when a box was flagged or an annotation file was unreadable)."""

from __future__ import annotations

from collections.abc import Sequence

from ..dataset import SAVE_FORMATS
from ..format_names import canonical_format
from ..propagate import propagate
from .common import EXIT_FOUND, EXIT_OK, CliError, open_dataset
from .review import add_effector_options, dataset_labels, dataset_parser, effector_from_args


def cmd_propagate(argv: Sequence[str]) -> int:
    p = dataset_parser("labelimg-rel propagate",
                       "Fill every frame without an annotation file that follows a labelled "
                       "frame with that frame's boxes and suggested relations (spelled as in "
                       "--predicates). Frames that have a file are never touched; written "
                       "frames are unverified.")
    add_effector_options(p)
    p.add_argument("--refine", action="store_true",
                   help="follow slowly moving boxes by image matching; poor matches are flagged")
    p.add_argument("--until", metavar="NAME", help="stop after this image")
    p.add_argument("--relations", choices=("suggest", "copy"), default="suggest",
                   help="suggest from the layout (default) or copy the source frame's")
    p.add_argument("--format", choices=SAVE_FORMATS, default="voc", type=canonical_format,
                   help="save as VOC + relations (default) or in the reference tool's JSON")
    p.add_argument("--dry-run", action="store_true", help="report, write nothing")
    a = p.parse_args(argv)
    labels = dataset_labels(a)
    dataset = open_dataset(a.image_dir, a.save_dir, a.format)
    dataset.writer = "propagate"
    if a.until is not None and a.until not in dataset.images:
        raise CliError(f"--until {a.until}: no such image in {a.image_dir}")
    pixel = effector_from_args(a, dataset.images)
    report = propagate(dataset, a.robot_label, pixel, a.refine, a.until, a.relations,
                       write=not a.dry_run, labels=labels)
    for carried in report.filled:
        if carried.flagged:
            print(f"flagged: {carried.ann.filename}: box(es) {', '.join(map(str, carried.flagged))}"
                  " matched poorly and stayed where they were")
    for line in report.unreadable:
        print(f"skipped: {line}")
    verb = "would fill" if a.dry_run else "filled"
    moved = sum(c.moved_robot for c in report.filled)
    print(f"{verb} {len(report.filled)} frame(s); {report.flagged_boxes} box(es) flagged; "
          f"robot box moved by pose in {moved}; {report.skipped_existing} frame(s) with a file "
          f"left untouched; {report.before_first} before the first labelled frame")
    return EXIT_FOUND if report.flagged_boxes or report.unreadable else EXIT_OK
