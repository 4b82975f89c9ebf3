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

from ..atomic import sweep_folders
from ..camera_io import load_camera
from ..dataset import SAVE_FORMATS
from ..errors import RefusedError
from ..export import DEFAULT_TEST_FRACTION, DICTS_NAME, H5_NAME, ExportOptions, export_vg
from ..format_names import canonical_format
from ..formats.common import short
from ..formats.vg import ImportReport, read_vg
from ..formats.voc import write_voc
from ..model import ImageAnnotation
from ..paths import load_label_set
from ..staged_writes import StagedFolder
from .coco import add_export_coco, add_import_coco, run_export_coco, run_import_coco
from .common import (
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    Parser,
    add_pose_source_options,
    add_sync_options,
    check_max_gap,
    existing_dir,
    existing_file,
    load_pose_arg,
    name_max,
    open_dataset,
    output_name,
    refuse_existing,
)
from .poses import check_times

EXPORT_EXITS = ("Exit 0 when everything was exported; 1 when it finished but skipped something "
                "(each listed); 2 on bad arguments, nothing usable, or an output folder it "
                "refuses (an input folder, a non-empty folder holding no previous export).")
IMPORT_EXITS = ("Exit 0 when everything was imported; 1 when an image or relationship was "
                "skipped (each listed); 2 on bad arguments, unreadable VG files, or existing "
                "annotation files without --overwrite.")


def require_h5py() -> None:
    """--sgg needs the optional h5py: say so in one line before anything is read or written."""
    try:
        import h5py  # noqa: F401
    except ImportError:
        raise CliError("--sgg needs h5py: pip install 'labelimg-rel[sgg]' (or export without "
                       "--sgg)") from None


def cmd_export(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel export", description="Export annotations. " + EXPORT_EXITS)
    sub = p.add_subparsers(dest="format", required=True, parser_class=Parser,
                           help="the format to write (labelimg-rel export vg --help)")
    v = sub.add_parser("vg", help="Visual Genome JSON (+ Scene-Graph-Benchmark h5 with --sgg)",
                       description="Export the folder's annotations as Visual Genome JSON (with "
                                   "--sgg also Scene-Graph-Benchmark's h5 layout). "
                                   + EXPORT_EXITS)
    v.add_argument("image_dir", help="folder of images (annotations beside them or --save-dir)")
    v.add_argument("-o", "--out", required=True,
                   help="export folder: new, empty, or a previous export (replaced whole)")
    v.add_argument("--save-dir", help="annotation folder (default: beside the images)")
    v.add_argument("--format", choices=SAVE_FORMATS, default="voc", type=canonical_format,
                   help="the folder's save format: which file is read when an image has both "
                        "an .xml and a .json (as the window reads it; default %(default)s)")
    v.add_argument("--only-verified", action="store_true",
                   help="export only images marked verified (Space in the window)")
    v.add_argument("--include-unlabelled", action="store_true",
                   help="also export images without an annotation file, with no objects")
    v.add_argument("--sgg", action="store_true", help=f"also write {H5_NAME} and {DICTS_NAME}")
    v.add_argument("--sgg-jpeg", action="store_true",
                   help="with --sgg: convert non-JPEG frames to JPEG for SGB's images/ folder")
    v.add_argument("--test-fraction", type=float, default=DEFAULT_TEST_FRACTION,
                   help="with --sgg: share of images in the h5 test split (default "
                        "%(default)g; the rest is train)")
    v.add_argument("--seed", type=int, default=0,
                   help="with --sgg: seed of the random train/test split (default 0)")
    v.add_argument("--poses", help="pose file or ROS bag: fills robot_position where an "
                                   "annotation has none")
    add_pose_source_options(v)
    add_sync_options(v)
    v.add_argument("--camera", help="camera.json or camera_info + transform: writes each "
                                    "robot position's pixel as robot_pixel")
    v.add_argument("--classes", help="class order file (default: the predefined classes)")
    v.add_argument("--predicates",
                   help="predicate order file (default: the packaged predefined_predicates.txt)")
    v.add_argument("--overwrite", action="store_true",
                   help="write the export files into a folder that holds other files (only "
                        "the export's own files are replaced; nothing is deleted)")
    add_export_coco(sub)
    a = p.parse_args(argv)
    if getattr(a, "coco", False):  # "format" is taken: vg's --format shares the name
        return run_export_coco(a)
    if not 0.0 <= a.test_fraction <= 1.0:  # also refuses nan
        raise CliError("--test-fraction must be between 0 and 1")
    check_times(a.tolerance_ms, a.offset_ms)
    check_max_gap(a.max_gap_ms)
    if a.sgg:
        require_h5py()
    dataset = open_dataset(a.image_dir, a.save_dir, a.format)
    labels = load_label_set(existing_file(a.classes, "--classes"),
                            existing_file(a.predicates, "--predicates"))
    poses = load_pose_arg(a.poses, a) if a.poses else None
    camera = load_camera(existing_file(a.camera, "--camera")) if a.camera else None
    opts = ExportOptions(a.only_verified, a.include_unlabelled, a.sgg, a.test_fraction, a.seed,
                         poses, tolerance_ms=a.tolerance_ms, offset_ms=a.offset_ms,
                         interpolate=a.interpolate, max_gap_ms=a.max_gap_ms,
                         sgg_jpeg=a.sgg_jpeg, camera=camera)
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
    if summary.duplicates:
        print(f"{summary.duplicates} repeated identical relation(s) exported once; their frames "
              "are in the export (`labelimg-rel check` lists them)")
    print(f"exported {summary.images} image(s), {summary.boxes} objects, {summary.relations} "
          f"relationships to {summary.out_dir}")
    if summary.excluded_unlabelled or summary.excluded_unverified:
        print(f"left out by choice: {summary.excluded_unlabelled} unlabelled, "
              f"{summary.excluded_unverified} not verified")
    if a.only_verified and a.include_unlabelled and summary.excluded_unlabelled:
        print("note: --include-unlabelled has no effect with --only-verified: an image without "
              "an annotation file was never verified")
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
    p = Parser(prog="labelimg-rel import", description="Import annotations. " + IMPORT_EXITS)
    sub = p.add_subparsers(dest="format", required=True, parser_class=Parser,
                           help="the format to read (labelimg-rel import vg --help)")
    v = sub.add_parser("vg", help="a VG folder into per-image VOC + relations files",
                       description="Read a Visual Genome folder (scene_graphs.json, or "
                                   "objects.json + relationships.json, with image_data.json) "
                                   "into one VOC + relations file per image. " + IMPORT_EXITS)
    v.add_argument("vg_dir", help="the Visual Genome folder")
    v.add_argument("-o", "--out", required=True, help="annotation folder to write")
    v.add_argument("--overwrite", action="store_true",
                   help="replace annotation files that already exist in the output folder")
    add_import_coco(sub)
    a = p.parse_args(argv)
    if getattr(a, "coco", False):
        return run_import_coco(a, write_imported)
    anns, report = read_vg(existing_dir(a.vg_dir, "VG folder"))
    if not anns and not report.problems:
        raise CliError(f"{a.vg_dir}: no images in the VG files")
    return write_imported(anns, report, a.out, a.overwrite)


def write_imported(anns: list[ImageAnnotation], report: ImportReport, out: str,
                   overwrite: bool, dropped: str = "relationships to missing objects") -> int:
    """One VOC file per imported image, all or nothing, never replacing an existing file
    without ``overwrite`` (shared by import vg and import coco)."""
    if os.path.exists(out) and not os.path.isdir(out):
        raise CliError(f"{out}: is a file, expected a folder")
    sweep_folders(out)
    targets: dict[str, ImageAnnotation] = {}
    longest = name_max(out)
    for ann in anns:
        base = output_name(ann.filename)
        target = os.path.join(out, os.path.splitext(base)[0] + ".xml") if base else None
        if target is None:
            report.skipped_images.append(f"{ann.filename!r}: file name is not a plain name "
                                         "inside the output folder")
        elif len(os.fsencode(os.path.basename(target))) > longest:
            report.skipped_images.append(f"{short(ann.filename)}: its annotation file name "
                                         f"would be longer than the {longest} bytes the file "
                                         "system allows")
        elif target in targets:
            report.skipped_images.append(f"{ann.filename!r}: a second image named {base}")
        elif base is not None:
            ann.filename = base
            targets[target] = ann
    refuse_existing(list(targets), overwrite)
    report.images = len(targets)
    report.boxes = sum(len(ann.boxes) for ann in targets.values())
    report.relations = sum(len(ann.relations) for ann in targets.values())
    # All or nothing, and the move into place is one locked step with the check: a file
    # another writer created meanwhile is not replaced (listed, exit 1) unless --overwrite.
    with StagedFolder(out, writer="import", replace=overwrite) as stage:
        for target, ann in targets.items():
            write_voc(ann, stage.path(os.path.basename(target)))
    for exc in stage.conflicts:
        print(f"not written: {exc}")
        lost = targets.pop(os.path.join(out, os.path.basename(exc.path)))
        report.images -= 1
        report.boxes -= len(lost.boxes)
        report.relations -= len(lost.relations)
    for line in report.skipped_images:
        print(f"skipped: {line}")
    for line in report.dangling:
        print(f"dangling: {line}")
    print(f"imported {report.images} image(s), {report.boxes} boxes, {report.relations} "
          f"relations into {out}; {len(report.skipped_images)} images skipped, "
          f"{len(report.dangling)} {dropped} dropped")
    return EXIT_FOUND if report.problems or stage.conflicts else EXIT_OK
