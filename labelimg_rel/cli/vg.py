"""``labelimg-rel export vg`` and ``labelimg-rel import vg``.

Exit codes: 0 everything was exported / imported; 1 it finished but skipped something (an
unreadable annotation, an image without size, a relationship to a missing object: each listed);
2 bad arguments, nothing usable (empty folder, unreadable VG files) or an output the command
refuses to write (an input folder, a non-empty folder that holds no previous export, existing
annotation files without --overwrite).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence

from ..camera_io import load_camera
from ..errors import RefusedError
from ..export import DICTS_NAME, H5_NAME, ExportOptions, export_vg
from ..formats.vg import read_vg
from ..formats.voc import write_voc
from ..model import ImageAnnotation
from ..paths import load_label_set
from ..sync import DEFAULT_TOLERANCE_MS
from .common import (
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    Parser,
    add_pose_source_options,
    existing_dir,
    existing_file,
    load_pose_arg,
    open_dataset,
    output_name,
    refuse_existing,
)
from .poses import check_times


def cmd_export(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel export", description="Export annotations. " + __doc__)
    sub = p.add_subparsers(dest="format", required=True, parser_class=Parser)
    v = sub.add_parser("vg", help="Visual Genome JSON (+ Scene-Graph-Benchmark h5 with --sgg)")
    v.add_argument("image_dir")
    v.add_argument("-o", "--out", required=True)
    v.add_argument("--save-dir", help="annotation folder (default: beside the images)")
    v.add_argument("--only-verified", action="store_true")
    v.add_argument("--include-unlabelled", action="store_true")
    v.add_argument("--sgg", action="store_true", help=f"also write {H5_NAME} and {DICTS_NAME}")
    v.add_argument("--sgg-jpeg", action="store_true",
                   help="with --sgg: convert non-JPEG frames to JPEG for SGB's images/ folder")
    v.add_argument("--test-fraction", type=float, default=0.0)
    v.add_argument("--seed", type=int, default=0)
    v.add_argument("--poses", help="pose file or ROS bag: fills robot_position where an "
                                   "annotation has none")
    add_pose_source_options(v)
    v.add_argument("--tolerance-ms", type=float, default=DEFAULT_TOLERANCE_MS,
                   help="largest image-to-pose time gap that still matches")
    v.add_argument("--offset-ms", type=float, default=0.0, help="added to every image time")
    v.add_argument("--interpolate", action="store_true",
                   help="positions between the two nearest poses (as in the window)")
    v.add_argument("--camera", help="camera.json or camera_info + transform: writes each "
                                    "robot position's pixel as robot_pixel")
    v.add_argument("--classes", help="class order file (default: the predefined classes)")
    v.add_argument("--predicates", help="predicate order file")
    v.add_argument("--overwrite", action="store_true",
                   help="write the export files into a folder that holds other files (only "
                        "the export's own files are replaced; nothing is deleted)")
    a = p.parse_args(argv)
    if not 0.0 <= a.test_fraction <= 1.0:  # also refuses nan
        raise CliError("--test-fraction must be between 0 and 1")
    check_times(a.tolerance_ms, a.offset_ms)
    dataset = open_dataset(a.image_dir, a.save_dir)
    labels = load_label_set(existing_file(a.classes, "--classes"),
                            existing_file(a.predicates, "--predicates"))
    poses = load_pose_arg(a.poses, a) if a.poses else None
    camera = load_camera(existing_file(a.camera, "--camera")) if a.camera else None
    opts = ExportOptions(a.only_verified, a.include_unlabelled, a.sgg, a.test_fraction, a.seed,
                         poses, tolerance_ms=a.tolerance_ms, offset_ms=a.offset_ms,
                         interpolate=a.interpolate, sgg_jpeg=a.sgg_jpeg, camera=camera)
    try:
        summary = export_vg(dataset, a.out, labels, opts, overwrite=a.overwrite)
    except RefusedError as exc:
        if a.overwrite:
            raise
        raise CliError(f"{exc} (or --overwrite to add the export files there, deleting "
                       "nothing)") from exc
    for line in summary.skipped:
        print(f"skipped: {line}")
    for line in summary.notes:
        print(f"note: {line}")
    print(f"exported {summary.images} image(s), {summary.boxes} objects, {summary.relations} "
          f"relationships to {summary.out_dir}")
    if summary.excluded_unlabelled or summary.excluded_unverified:
        print(f"left out by choice: {summary.excluded_unlabelled} unlabelled, "
              f"{summary.excluded_unverified} not verified")
    if summary.unverified_reference:
        print(f"note: {summary.images} of {summary.images + summary.excluded_unverified} "
              f"labelled images are verified; {summary.unverified_reference} are reference JSON "
              "files, which carry no verified flag (open them in the window and press Space to "
              "verify, or export without --only-verified)")
    print(f"skipped with problems: {len(summary.skipped)}")
    print("label_to_idx: " + json.dumps(summary.label_to_idx))
    print("predicate_to_idx: " + json.dumps(summary.predicate_to_idx))
    return EXIT_FOUND if summary.skipped else EXIT_OK


def cmd_import(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel import", description="Import annotations. " + __doc__)
    sub = p.add_subparsers(dest="format", required=True, parser_class=Parser)
    v = sub.add_parser("vg", help="a VG folder into per-image VOC + relations files")
    v.add_argument("vg_dir")
    v.add_argument("-o", "--out", required=True, help="annotation folder to write")
    v.add_argument("--overwrite", action="store_true",
                   help="replace annotation files that already exist in the output folder")
    a = p.parse_args(argv)
    anns, report = read_vg(existing_dir(a.vg_dir, "VG folder"))
    if not anns and not report.problems:
        raise CliError(f"{a.vg_dir}: no images in the VG files")
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        raise CliError(f"{a.out}: is a file, expected a folder")
    targets: dict[str, ImageAnnotation] = {}
    for ann in anns:
        base = output_name(ann.filename)
        target = os.path.join(a.out, os.path.splitext(base)[0] + ".xml") if base else None
        if target is None:
            report.skipped_images.append(f"{ann.filename!r}: file name is not a plain name "
                                         "inside the output folder")
        elif target in targets:
            report.skipped_images.append(f"{ann.filename!r}: a second image named {base}")
        elif base is not None:
            ann.filename = base
            targets[target] = ann
    refuse_existing(list(targets), a.overwrite)
    report.images = len(targets)
    report.boxes = sum(len(ann.boxes) for ann in targets.values())
    report.relations = sum(len(ann.relations) for ann in targets.values())
    for target, ann in targets.items():
        write_voc(ann, target)
    for line in report.skipped_images:
        print(f"skipped: {line}")
    for line in report.dangling:
        print(f"dangling: {line}")
    print(f"imported {report.images} image(s), {report.boxes} boxes, {report.relations} "
          f"relations into {a.out}; {len(report.skipped_images)} images skipped, "
          f"{len(report.dangling)} relationships to missing objects dropped")
    return EXIT_FOUND if report.problems else EXIT_OK
