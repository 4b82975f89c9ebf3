"""``labelimg-rel calibrate``: a camera (base coordinates -> pixels) from end-effector clicks.

POINTS.csv has a header naming ``image``, ``u`` and ``v`` (other columns are ignored): the image
file name and the pixel where the end effector is seen. Each image's time comes from its name (or
``--image-stamps``); its end-effector position is the pose track interpolated at that time.

Exit 0: camera written; 1: written, but some clicks were skipped (no such image, no timestamp, no
pose near the image time, outside the image), each listed; 2: bad input, too few or degenerate
points (one line says why).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
from collections.abc import Sequence

import numpy as np

from ..camera import CalibrationError, CalibrationResult, estimate_offset, fit_dlt
from ..camera_io import save_camera
from ..dataset import list_images
from ..errors import AnnotationFileError
from ..formats.image_stamps import load_image_stamps
from ..images import image_size
from ..pose_track import PoseTrack
from ..sync import DEFAULT_TOLERANCE_MS, MAX_GAP_PERIODS, stamps_for_images, sync
from .common import (
    EXIT_BAD_INPUT,
    EXIT_FOUND,
    EXIT_OK,
    CliError,
    Parser,
    add_pose_source_options,
    check_max_gap,
    existing_dir,
    existing_file,
    load_pose_arg,
    refuse_existing,
)

MAX_LISTED = 10
MAX_SEARCH_MS = 10_000.0  # a clock offset beyond 10 s is a wrong pose file, not a lag


def load_points(path: str) -> list[tuple[str, float, float, int]]:
    """(image name, u, v, line number) per click; a malformed row is an error naming its line."""
    try:
        with open(path, encoding="utf-8-sig", newline="") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise AnnotationFileError(path, f"cannot read: {reason}") from exc
    except csv.Error as exc:
        raise AnnotationFileError(path, f"not a CSV file: {exc}") from exc
    body = [(no, r) for no, r in enumerate(rows, 1) if any(c.strip() for c in r)]
    if not body:
        raise AnnotationFileError(path, "empty; expected a header image,u,v and one row a click")
    header = [c.strip().lower() for c in body[0][1]]
    missing = [k for k in ("image", "u", "v") if k not in header]
    if missing:
        raise AnnotationFileError(path, f"line {body[0][0]}: header lacks "
                                        f"{', '.join(missing)} (expected image,u,v)")
    ci, cu, cv = (header.index(k) for k in ("image", "u", "v"))
    out = []
    for no, row in body[1:]:
        if row[0].lstrip().startswith("#"):
            continue
        try:
            name, u, v = row[ci].strip(), float(row[cu]), float(row[cv])
        except (IndexError, ValueError):
            raise AnnotationFileError(path, f"line {no}: expected image,u,v with numeric u and "
                                            f"v, got {','.join(row)!r}") from None
        if not name or not (math.isfinite(u) and math.isfinite(v)):
            raise AnnotationFileError(path, f"line {no}: empty image name or non-finite pixel")
        out.append((os.path.basename(name), u, v, no))
    return out


def _parser() -> Parser:
    p = Parser(prog="labelimg-rel calibrate",
               description="Fit a camera (robot base coordinates -> pixels) from clicks on the "
                           "end effector; writes camera.json.")
    p.add_argument("image_dir", help="folder of the clicked images (named by time stamp)")
    p.add_argument("pose_file", help="pose file or ROS bag")
    add_pose_source_options(p)
    p.add_argument("--points", required=True, help="CSV with a header image,u,v")
    p.add_argument("-o", "--output", required=True, help="camera file to write (camera.json)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing output file")
    p.add_argument("--image-stamps", help="EuRoC data.csv, TUM rgb.txt or image,stamp CSV")
    p.add_argument("--tolerance-ms", type=float, default=DEFAULT_TOLERANCE_MS,
                   help="largest gap to the nearest pose, used with --nearest and where no "
                        "two poses around the image are within --max-gap-ms (default "
                        "%(default)g)")
    p.add_argument("--offset-ms", type=float, default=0.0,
                   help="added to every image time (default 0)")
    p.add_argument("--nearest", action="store_true",
                   help="take the nearest pose (default: blend the two poses around the "
                        "image time)")
    p.add_argument("--max-gap-ms", type=float,
                   help="blending bridges pose gaps up to this (default "
                        f"{MAX_GAP_PERIODS:g} times the track's median pose period)")
    p.add_argument("--record-time", action="store_true",
                   help="use the bag record time instead of the header stamp")
    p.add_argument("--threshold-px", type=float,
                   help="outlier threshold (default: 3 sigma of the inliers, at least 2 px)")
    p.add_argument("--no-robust", action="store_true", help="use every click, flag none")
    p.add_argument("--estimate-offset", action="store_true",
                   help="also find the image-to-pose clock offset that fits the clicks best "
                        "and fit the camera at it")
    p.add_argument("--search-ms", type=float, default=500.0,
                   help="offsets searched: --offset-ms +- this (default %(default)g)")
    return p


def cmd_calibrate(argv: Sequence[str]) -> int:
    """Run the command; errors become one line on stderr and exit 2 (also when called alone)."""
    try:
        return _run(argv)
    except (CliError, CalibrationError, AnnotationFileError) as exc:
        print(f"labelimg-rel: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT


def _run(argv: Sequence[str]) -> int:
    a = _parser().parse_args(argv)
    existing_dir(a.image_dir, "image folder")
    existing_file(a.points, "--points")
    existing_file(a.image_stamps, "--image-stamps")
    refuse_existing([a.output], a.overwrite, "camera file")
    for flag, value, top in (("--tolerance-ms", a.tolerance_ms, 10_000.0),
                             ("--search-ms", a.search_ms, MAX_SEARCH_MS),
                             ("--threshold-px", a.threshold_px, 1e6)):
        if value is not None and not 0 < value <= top:
            raise CliError(f"{flag} {value:g}: must be more than 0 and at most {top:g}")
    check_max_gap(a.max_gap_ms)
    if not abs(a.offset_ms) <= 3.6e6:
        raise CliError(f"--offset-ms {a.offset_ms:g}: must be finite, at most an hour")
    clicks = load_points(a.points)
    if not clicks:
        raise CliError(f"{a.points}: no clicks (rows image,u,v after the header)")
    images = set(list_images(a.image_dir))
    skipped: list[str] = []
    present = []
    size_cache: dict[str, tuple[int, int]] = {}
    for name, u, v, no in clicks:
        if name not in images:
            skipped.append(f"line {no}: {name}: no such image in {a.image_dir}")
            continue
        if name not in size_cache:
            try:
                size_cache[name] = image_size(os.path.join(a.image_dir, name))
            except AnnotationFileError as exc:
                skipped.append(f"line {no}: {name}: {exc.reason}")
                continue
        w, h = size_cache[name]
        if not (0 <= u <= w and 0 <= v <= h):
            skipped.append(f"line {no}: {name}: pixel ({u:g}, {v:g}) outside the {w}x{h} image")
            continue
        present.append((name, u, v, no))
    track = load_pose_arg(a.pose_file, a, "pose file", a.record_time)
    stamp_list = load_image_stamps(a.image_stamps) if a.image_stamps else None
    stamps, known = stamps_for_images([c[0] for c in present], stamp_list)
    for c in (c for c, k in zip(present, known, strict=True) if not k):
        skipped.append(f"line {c[3]}: {c[0]}: no timestamp in the name or --image-stamps list")
    rows = [c for c, k in zip(present, known, strict=True) if k]
    stamps = stamps[known]
    uv = np.array([[c[1], c[2]] for c in rows], dtype=np.float64).reshape(-1, 2)
    robust = not a.no_robust
    offset_line = None
    if a.estimate_offset:
        found = estimate_offset(track, stamps, uv, search_ms=(a.offset_ms - a.search_ms,
                                                              a.offset_ms + a.search_ms),
                                robust=robust, max_gap_ms=a.max_gap_ms,
                                threshold_px=a.threshold_px)
        for c in (c for c, u in zip(rows, found.used, strict=True) if not u):
            skipped.append(f"line {c[3]}: {c[0]}: poses do not cover the image time "
                           f"+- {a.search_ms:g} ms")
        rows = [c for c, u in zip(rows, found.used, strict=True) if u]
        offset = found.offset_ms
        at_start = _rms_at(track, stamps[found.used], uv[found.used], a, robust)
        offset_line = (f"clock offset {offset:+.1f} ms: RMS {found.rms_px:.2f} px "
                       f"(at --offset-ms {a.offset_ms:g}: {at_start})")
        if found.at_edge:
            offset_line += "; at the edge of the search window, widen --search-ms"
        result = found.result
        assert result is not None  # no camera was given, so one was fitted
    else:
        offset = a.offset_ms
        res = sync(stamps, track, a.tolerance_ms, offset, not a.nearest, a.max_gap_ms)
        for c in (c for c, m in zip(rows, res.matched, strict=True) if not m):
            skipped.append(f"line {c[3]}: {c[0]}: no pose within {a.tolerance_ms:g} ms"
                           + ("" if a.nearest else ", nor two around it within --max-gap-ms"))
        rows = [c for c, m in zip(rows, res.matched, strict=True) if m]
        result = fit_dlt(res.xyz[res.matched], uv[res.matched], robust=robust,
                         threshold_px=a.threshold_px)
        result.offset_ms = offset
    cam = result.camera
    sizes = {size_cache[c[0]] for c in rows}
    if len(sizes) == 1:
        cam.image_size = sizes.pop()
    cam.source = (f"calibrate: {result.n_inliers} of {result.n_points} clicks from "
                  f"{os.path.basename(a.points)}, poses {os.path.basename(a.pose_file)}")
    save_camera(cam, a.output, result)
    _report(rows, result, skipped, offset_line, a)
    print(f"wrote {a.output}")
    return EXIT_FOUND if skipped else EXIT_OK


def _rms_at(track: PoseTrack, stamps: np.ndarray, uv: np.ndarray, a: argparse.Namespace,
            robust: bool) -> str:
    """The RMS at the offset the user gave, for comparison (or why there is none)."""
    res = sync(stamps, track, a.tolerance_ms, a.offset_ms, not a.nearest, a.max_gap_ms)
    try:
        fit = fit_dlt(res.xyz[res.matched], uv[res.matched], robust=robust,
                      threshold_px=a.threshold_px)
    except CalibrationError as exc:
        return f"no fit, {exc}"
    return f"{fit.rms_px:.2f} px"


def _report(rows: list[tuple[str, float, float, int]], result: CalibrationResult,
            skipped: list[str], offset_line: str | None, a: argparse.Namespace) -> None:
    for line in skipped[:MAX_LISTED]:
        print(f"skipped {line}")
    if len(skipped) > MAX_LISTED:
        print(f"skipped {len(skipped) - MAX_LISTED} more click(s)")
    n_out = result.n_points - result.n_inliers
    print(f"{result.n_points} points: {result.n_inliers} inliers, {n_out} outlier(s)"
          + (f" (threshold {result.threshold_px:.1f} px)" if result.threshold_px else ""))
    inl = np.flatnonzero(result.inliers)
    worst = int(inl[np.argmax(result.residuals_px[inl])])
    print(f"RMS reprojection error {result.rms_px:.2f} px; worst inlier "
          f"{result.residuals_px[worst]:.2f} px at {rows[worst][0]} (line {rows[worst][3]})")
    for i in np.flatnonzero(~result.inliers)[:MAX_LISTED]:
        print(f"outlier: {rows[i][0]} (line {rows[i][3]}) is {result.residuals_px[i]:.1f} px "
              "from the fitted projection; check that click")
    if offset_line:
        print(offset_line)
        print(f"apply it: labelimg-rel poses check {a.image_dir} {a.pose_file} "
              f"--offset-ms {result.offset_ms:.1f} --interpolate (the camera was fitted at it)")
