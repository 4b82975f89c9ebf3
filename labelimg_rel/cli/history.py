"""``labelimg-rel history``: the kept versions of an annotation file, and putting one back.

``history FILE`` lists them newest first (exit 0; 1 when the file lost relations another tool
stripped, said on the last line). ``--restore N`` writes version N back as the file (itself
kept, as ``restore``); ``--restore-relations`` puts back the relations, ids and robot position
another tool dropped, onto the matching boxes (each match listed). ``history DIR --keep N
--max-mb M`` sets the folder's bounds (every writer of ours honours them).
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from ..dataset_listing import parse_annotation_bytes
from ..errors import AnnotationFileError
from ..history import HistoryLimits, limits_for, restore_version, set_limits, versions
from ..locked_write import read_current
from ..relations_lost import find_relations_lost
from ..repairs import restore_lost_relations
from .common import EXIT_FOUND, EXIT_OK, CliError, Parser, existing_dir


def cmd_history(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel history",
               description="The kept versions of an annotation file, newest first (exit 1 "
                           "when another tool stripped its relations). --restore N writes "
                           "version N back; --restore-relations puts back the relations, ids "
                           "and robot position another tool (LabelImg) dropped, onto the "
                           "matching boxes. With a folder, --keep/--max-mb set its bounds.")
    p.add_argument("path", metavar="FILE", help="an annotation file (.xml or .json), or with "
                                                "--keep/--max-mb its folder")
    act = p.add_mutually_exclusive_group()
    act.add_argument("--restore", type=int, metavar="N",
                     help="write version N back as the file")
    act.add_argument("--restore-relations", action="store_true",
                     help="put back the relations another tool (LabelImg) dropped")
    p.add_argument("--images", action="append", default=[], metavar="DIR",
                   help="image folder (a reference JSON needs the image sizes)")
    p.add_argument("--keep", type=int, metavar="N",
                   help=f"versions kept per file (default {HistoryLimits().max_versions}; "
                        "0 turns the history off)")
    p.add_argument("--max-mb", type=float, metavar="M",
                   help=f"size of the folder's whole history (default "
                        f"{HistoryLimits().max_bytes // (1024 * 1024)} MB)")
    a = p.parse_args(argv)
    if a.keep is not None or a.max_mb is not None:
        return _set_limits(a.path, a.keep, a.max_mb)
    path = os.path.abspath(a.path)
    if os.path.isdir(path):
        raise CliError(f"{a.path}: is a folder; name an annotation file (or give --keep / "
                       "--max-mb to set the folder's bounds)")
    image_dirs = [existing_dir(d, "--images") for d in a.images] or [os.path.dirname(path)]
    if a.restore is not None:
        current = read_current(path)
        stamp = current[1] if current is not None else None
        restore_version(path, a.restore, stamp)
        print(f"restored version #{a.restore} as {path} (kept in its history as 'restore')")
        return EXIT_OK
    if a.restore_relations:
        lost = restore_lost_relations(path, image_dirs)
        if lost is None:
            print(f"{path}: no relations were lost (nothing to restore)")
            return EXIT_OK
        for match in lost.matches:
            print(match.describe())
        print(f"restored {len(lost.restorable)} relation(s) from version #{lost.version.index}"
              f" into {path}" + (f"; {lost.unplaceable} name boxes no longer there"
                                 if lost.unplaceable else ""))
        return EXIT_OK
    return _list(path, image_dirs)


def _list(path: str, image_dirs: list[str]) -> int:
    kept = versions(path)
    if not kept:
        print(f"{path}: no kept versions (written by no writer of ours yet)")
        return EXIT_OK
    print(f"{'#':>4}  {'time':19}  {'writer':9}  {'boxes':>5}  {'relations':>9}")
    for v in kept:
        local = v.time.astimezone().strftime("%Y-%m-%d %H:%M:%S")
        print(f"{v.index:>4}  {local:19}  {v.writer:9}  {_n(v.boxes):>5}  "
              f"{_n(v.relations):>9}")
    found = read_current(path)
    if found is None:
        print(f"{path} does not exist now; `--restore N` brings a version back")
        return EXIT_OK
    try:
        current = parse_annotation_bytes(found[0], path, image_dirs)
    except AnnotationFileError:
        return EXIT_OK
    lost = find_relations_lost(current, path, found[0], image_dirs)
    if lost is not None:
        print(f"{path}: {lost.message()}")
        return EXIT_FOUND
    return EXIT_OK


def _n(value: int | None) -> str:
    return "?" if value is None else str(value)


def _set_limits(folder: str, keep: int | None, max_mb: float | None) -> int:
    if os.path.isfile(folder):
        folder = os.path.dirname(os.path.abspath(folder))
    existing_dir(folder, "folder")
    if (keep is not None and keep < 0) or (max_mb is not None and not 0 <= max_mb < 1e9):
        raise CliError("--keep and --max-mb must not be negative")
    old = limits_for(folder)
    limits = HistoryLimits(old.max_versions if keep is None else keep,
                           old.max_bytes if max_mb is None else int(max_mb * 1024 * 1024))
    set_limits(folder, limits)
    print(f"{folder}: history keeps {limits.max_versions} version(s) per file, "
          f"{limits.max_bytes / (1024 * 1024):g} MB in all")
    return EXIT_OK
