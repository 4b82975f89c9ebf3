"""``labelimg-rel export coco`` and ``labelimg-rel import coco``."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from ..dataset import SAVE_FORMATS
from ..export_coco import CocoPoses, coco_target_is_input, coco_target_ok, export_coco
from ..format_names import canonical_format
from ..formats.coco import parse_coco
from ..formats.common import read_file_bytes
from ..formats.vg import ImportReport
from ..limits import MAX_VG_FILE_BYTES
from ..model import ImageAnnotation
from ..paths import load_label_set
from .common import (
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    add_pose_source_options,
    add_sync_options,
    check_max_gap,
    existing_file,
    load_pose_arg,
    open_dataset,
    refuse_existing,
)
from .poses import check_times

WriteImported = Callable[[list[ImageAnnotation], ImportReport, str, bool, str], int]
COCO_EXITS = ("Exit 0 when everything was exported; 1 when an unreadable annotation was "
              "skipped (each listed); 2 on bad arguments or an existing file without "
              "--overwrite.")


def add_export_coco(sub: argparse._SubParsersAction) -> None:
    c = sub.add_parser("coco", help="COCO instances JSON (+ relationships, robot positions)",
                       description="Export the folder's boxes as one COCO instances JSON "
                                   "file; relations go under the extra keys 'relationships' "
                                   "and 'predicates', each image's robot position under "
                                   "'robot_position'. " + COCO_EXITS)
    c.add_argument("image_dir", help="folder of images (annotations beside them or --save-dir)")
    c.add_argument("-o", "--out", required=True, help="the .json file to write")
    c.add_argument("--save-dir", help="annotation folder (default: beside the images)")
    c.add_argument("--format", choices=SAVE_FORMATS, default="voc", type=canonical_format,
                   help="the folder's save format (which file wins when an image has both; "
                        "default %(default)s)")
    c.add_argument("--only-verified", action="store_true", help="export verified images only")
    c.add_argument("--include-unlabelled", action="store_true",
                   help="also list images without an annotation file (no boxes)")
    c.add_argument("--poses", help="pose file or ROS bag: fills each image's robot_position "
                                   "where its annotation has none")
    add_pose_source_options(c)
    add_sync_options(c)
    c.add_argument("--classes", help="category order file (default: the predefined classes)")
    c.add_argument("--predicates",
                   help="predicate order file (default: the packaged predefined_predicates.txt)")
    c.add_argument("--overwrite", action="store_true", help="replace an existing --out file")
    c.set_defaults(coco=True)


def run_export_coco(a: argparse.Namespace) -> int:
    why = coco_target_ok(a.out)
    if why:
        raise CliError(f"{a.out}: {why}")
    check_times(a.tolerance_ms, a.offset_ms)
    check_max_gap(a.max_gap_ms)
    dataset = open_dataset(a.image_dir, a.save_dir, a.format)
    why = coco_target_is_input(a.out, dataset, a.poses)
    if why:  # even with --overwrite: the export would destroy what it reads
        raise CliError(f"{a.out}: {why}")
    refuse_existing([a.out], a.overwrite, "export file")
    labels = load_label_set(existing_file(a.classes, "--classes"),
                            existing_file(a.predicates, "--predicates"))
    poses = None
    if a.poses:
        poses = CocoPoses(load_pose_arg(a.poses, a), a.tolerance_ms, a.offset_ms,
                          a.interpolate, a.max_gap_ms)
    summary = export_coco(dataset, a.out, labels, a.include_unlabelled, a.only_verified, poses)
    for line in summary.skipped:
        print(f"skipped: {line}")
    print(f"exported {summary.images} image(s), {summary.boxes} annotations, "
          f"{summary.relations} relationships to {a.out}"
          + (f"; {summary.left_out} left out by choice" if summary.left_out else ""))
    if poses is not None:
        print(f"robot position for {summary.positioned} of {summary.images} image(s): "
              f"{summary.from_poses} synced from {a.poses} (tolerance {a.tolerance_ms:g} ms), "
              f"{summary.positioned - summary.from_poses} from their annotation files")
    return EXIT_FOUND if summary.skipped else EXIT_OK


def add_import_coco(sub: argparse._SubParsersAction) -> None:
    c = sub.add_parser("coco", help="a COCO instances JSON into per-image VOC files",
                       description="Read a COCO instances file (and the relationships of an "
                                   "export coco file) into one VOC + relations file per image, "
                                   "all or nothing. Exit 0 when everything was imported; 1 "
                                   "when an image, annotation or relationship was skipped "
                                   "(each listed); 2 on bad arguments, a file that is no COCO "
                                   "instances file, or existing files without --overwrite.")
    c.add_argument("coco_file", help="the COCO instances .json")
    c.add_argument("-o", "--out", required=True, help="annotation folder to write")
    c.add_argument("--overwrite", action="store_true",
                   help="replace annotation files that already exist in the output folder")
    c.set_defaults(coco=True)


def run_import_coco(a: argparse.Namespace, write_imported: WriteImported) -> int:
    path = existing_file(a.coco_file, "COCO file")
    anns, coco_report = parse_coco(read_file_bytes(path, MAX_VG_FILE_BYTES), path)
    if not anns and not coco_report.skipped:
        raise CliError(f"{path}: no images in the COCO file")
    report = ImportReport(skipped_images=list(coco_report.skipped),
                          dangling=list(coco_report.dropped))
    return write_imported(anns, report, a.out, a.overwrite,
                          "annotations or relationships not in their image")
