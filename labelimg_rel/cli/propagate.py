"""``labelimg-rel propagate``: fill the unlabelled frames of a sequence from the nearest earlier
labelled frame (exit 1 when a box was flagged or an annotation file was unreadable)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..dataset import SAVE_FORMATS, Dataset
from ..formats.poses import load_poses
from ..propagate import EffectorPixel, propagate
from ..sync import DEFAULT_TOLERANCE_MS, sync_images
from .common import EXIT_FOUND, EXIT_OK, CliError, Parser, existing_file, open_dataset


def effector_pixels(dataset: Dataset, pose_file: str, camera_file: str,
                    tolerance_ms: float = DEFAULT_TOLERANCE_MS, offset_ms: float = 0.0,
                    interpolate: bool = False) -> EffectorPixel:
    """Image name -> the end effector's pixel (pose synced to the image, then projected)."""
    from ..formats.camera_file import load_camera

    camera = load_camera(camera_file)
    track = load_poses(pose_file)
    res, _known = sync_images(dataset.images, track, None, tolerance_ms, offset_ms, interpolate)
    uv = camera.project(np.asarray(res.xyz, dtype=np.float64))
    row = {name: i for i, name in enumerate(dataset.images)}

    def pixel(name: str) -> tuple[float, float] | None:
        i = row.get(name)
        if i is None or not res.matched[i] or not np.isfinite(uv[i]).all():
            return None
        return float(uv[i, 0]), float(uv[i, 1])

    return pixel


def cmd_propagate(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel propagate",
               description="Fill every frame without an annotation file that follows a labelled "
                           "frame with that frame's boxes and suggested relations. Frames that "
                           "have a file are never touched; written frames are unverified.")
    p.add_argument("image_dir")
    p.add_argument("--save-dir", help="annotation folder (default: beside the images)")
    p.add_argument("--poses", help="pose file (with --camera: the robot box follows the pose)")
    p.add_argument("--camera", help="camera.json (see `labelimg-rel calibrate`)")
    p.add_argument("--tolerance-ms", type=float, default=DEFAULT_TOLERANCE_MS)
    p.add_argument("--offset-ms", type=float, default=0.0)
    p.add_argument("--interpolate", action="store_true")
    p.add_argument("--refine", action="store_true",
                   help="follow slowly moving boxes by image matching; poor matches are flagged")
    p.add_argument("--until", metavar="NAME", help="stop after this image")
    p.add_argument("--robot-label", default="robot manipulator")
    p.add_argument("--relations", choices=("suggest", "copy"), default="suggest",
                   help="suggest from the layout (default) or copy the source frame's")
    p.add_argument("--format", choices=SAVE_FORMATS, default="voc",
                   help="save as VOC + relations (default) or in the reference tool's JSON")
    p.add_argument("--dry-run", action="store_true", help="report, write nothing")
    a = p.parse_args(argv)
    if (a.poses is None) != (a.camera is None):
        raise CliError("--poses and --camera go together (the robot box follows the projected "
                       "end effector)")
    if not (0 < a.tolerance_ms < float("inf")) or not np.isfinite(a.offset_ms):
        raise CliError("--tolerance-ms must be a positive number and --offset-ms finite")
    dataset = open_dataset(a.image_dir, a.save_dir, a.format)
    if a.until is not None and a.until not in dataset.images:
        raise CliError(f"--until {a.until}: no such image in {a.image_dir}")
    pixel = None
    if a.poses:
        pixel = effector_pixels(dataset, existing_file(a.poses, "--poses"),
                                existing_file(a.camera, "--camera"), a.tolerance_ms,
                                a.offset_ms, a.interpolate)
    report = propagate(dataset, a.robot_label, pixel, a.refine, a.until, a.relations,
                       write=not a.dry_run)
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
