"""Shared pieces of the subcommands: exit codes, the one-line error, the parser, and the checks
every command makes on the paths it is given before it reads or writes anything."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import NoReturn, overload

from ..atomic import sweep_folders
from ..dataset import Dataset
from ..errors import not_a_folder
from ..images import IMAGE_EXTENSIONS
from ..pose_track import PoseTrack
from ..sync import DEFAULT_TOLERANCE_MS, MAX_GAP_PERIODS

EXIT_OK, EXIT_FOUND, EXIT_BAD_INPUT = 0, 1, 2


class CliError(Exception):
    """A one-line reason to print before exiting with EXIT_BAD_INPUT."""


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors: argparse prints the whole usage block and exits itself;
    we name what is wrong (a missing argument by its usage name) and where the help is."""

    def error(self, message: str) -> NoReturn:
        required = "the following arguments are required: "
        if message.startswith(required):
            names = [n if n.startswith("-") else n.upper()
                     for n in message[len(required):].split(", ")]
            message = f"missing {', '.join(names)}"
        command = self.prog.removeprefix("labelimg-rel").strip()
        raise CliError(f"{command + ': ' if command else ''}{message} (see {self.prog} --help)")


def existing_dir(path: str, what: str) -> str:
    """``path`` when it is a folder; a typo must not give an empty "successful" run."""
    if not os.path.isdir(path):
        raise CliError(f"{what} {path}: {not_a_folder(path)}")
    return path


@overload
def existing_file(path: str, what: str) -> str: ...
@overload
def existing_file(path: None, what: str) -> None: ...
def existing_file(path: str | None, what: str) -> str | None:
    if path is None:
        return None
    if not os.path.exists(path):
        raise CliError(f"{what} {path}: no such file")
    if os.path.isdir(path):
        raise CliError(f"{what} {path}: is a folder, expected a file")
    return path


def add_pose_source_options(p: argparse.ArgumentParser) -> None:
    """--topic/--frame/--relative-to: which bag topic (and tf child frame) gives the poses."""
    p.add_argument("--topic", help="ROS bag: the pose topic (see 'labelimg-rel poses topics')")
    p.add_argument("--frame", help="ROS bag tf / TransformStamped: the child frame to follow")
    p.add_argument("--relative-to", help="ROS bag tf: the reference frame (default: tf root)")


# What a label option uses when no file is named: the files packaged with labelimg-rel.
CLASSES_HELP = "predefined classes, one a line (default: the packaged predefined_classes.txt)"
PREDICATES_HELP = ("predefined predicates, one a line (default: the packaged "
                   "predefined_predicates.txt)")
INVERSES_HELP = ("inverse predicate pairs file ('a | b' per line; default: the packaged pairs, "
                 "none with --predicates)")

INTERPOLATE_HELP = ("blend the two poses around the image time when they are at most "
                    "--max-gap-ms apart (else: the nearest pose within the tolerance)")
MAX_GAP_HELP = (f"--interpolate bridges pose gaps up to this (default {MAX_GAP_PERIODS:g} "
                "times the track's median pose period)")


def add_sync_options(p: argparse.ArgumentParser) -> None:
    """--tolerance-ms/--offset-ms/--interpolate/--max-gap-ms: the one pose sync rule that the
    window, every command and the calibration share (labelimg_rel.sync)."""
    p.add_argument("--tolerance-ms", type=float, default=DEFAULT_TOLERANCE_MS,
                   help="largest image-to-pose time gap for the nearest pose (default "
                        "%(default)g)")
    p.add_argument("--offset-ms", type=float, default=0.0,
                   help="clock offset added to every image time (default 0)")
    p.add_argument("--interpolate", action="store_true", help=INTERPOLATE_HELP)
    p.add_argument("--max-gap-ms", type=float, help=MAX_GAP_HELP)


def check_max_gap(value: float | None) -> None:
    """Refuse a gap no sync could mean (one line, exit 2); None keeps the track's default."""
    if value is not None and not (math.isfinite(value) and 0 <= value <= 86_400_000):
        raise CliError(f"--max-gap-ms must be a number from 0 to 86400000 (one day), "
                       f"got {value:g}")


def load_pose_arg(path: str, a: argparse.Namespace, what: str = "--poses",
                  record_time: bool = False) -> PoseTrack:
    """The track of a pose file or bag named on the command line (one-line errors)."""
    if not os.path.exists(path):
        raise CliError(f"{what} {path}: no such file or bag")
    _refuse_structured_file(path, what)
    from ..formats.pose_sources import load_pose_source

    progress = TerminalProgress("reading poses")  # a line on a terminal, nothing in a pipe
    try:
        return load_pose_source(path, "record" if record_time else "header",
                                getattr(a, "topic", None), getattr(a, "frame", None),
                                getattr(a, "relative_to", None), progress)
    finally:
        progress.close()


def _refuse_structured_file(path: str, what: str) -> None:
    """A JSON or XML file (a camera.json, an annotation) given as poses: say what it is instead
    of quoting its first line as a column list."""
    try:
        if not os.path.isfile(path) or os.stat(path).st_size == 0:
            return  # folders are bags; FIFOs are not peeked (the reader refuses them)
        with open(path, "rb") as fh:
            head = fh.read(512).lstrip(b"\xef\xbb\xbf \t\r\n")
    except OSError:
        return  # the reader names the error
    kind = {b"{": "a JSON file", b"[": "a JSON file", b"<": "an XML file"}.get(head[:1])
    if kind is not None:
        raise CliError(f"{what} {path}: {kind}, not a pose table (expected CSV, TUM or EuRoC "
                       "rows of a time and x, y, z, or a ROS bag)")


def open_dataset(image_dir: str, save_dir: str | None, save_format: str = "voc") -> Dataset:
    """The dataset, refusing a missing image folder or save dir and a folder with no images."""
    existing_dir(image_dir, "image folder")
    if save_dir is not None:
        existing_dir(save_dir, "--save-dir")
    sweep_folders(image_dir, save_dir)  # a run with nothing to write sweeps too
    dataset = Dataset(image_dir, save_dir, save_format)
    if not dataset.images:
        raise CliError(f"{image_dir}: no images in this folder (looked for "
                       f"{', '.join(sorted(IMAGE_EXTENSIONS))})")
    return dataset


def output_name(name: str) -> str | None:
    """A file name reduced to its base name so a write stays inside its output folder; None for
    a name that still escapes or is not a plain name (``..``, empty, NUL, a hidden dot name)."""
    base = name.replace("\\", "/").rsplit("/", 1)[-1].strip()
    if not base or base in (".", "..") or base.startswith(".") or "\0" in base:
        return None
    return base


def name_max(folder: str) -> int:
    """The longest file name (bytes) the file system of ``folder`` (or its nearest existing
    parent) takes; 255 where it cannot say."""
    probe = os.path.abspath(folder)
    while not os.path.isdir(probe) and os.path.dirname(probe) != probe:
        probe = os.path.dirname(probe)
    try:
        return int(os.pathconf(probe, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def refuse_existing(paths: list[str], overwrite: bool, what: str = "annotation file") -> None:
    """Refuse, before writing anything, to replace existing files unless ``--overwrite``."""
    if overwrite:
        return
    existing = [p for p in paths if os.path.lexists(p)]
    if existing:
        more = f" and {len(existing) - 1} more" if len(existing) > 1 else ""
        raise CliError(f"{existing[0]}{more}: {what}(s) already exist; not replaced "
                       "(use --overwrite to replace them)")


class TerminalProgress:
    """A progress callback that redraws one stderr line, at most every 0.2 s, on a terminal only
    (a log file or a pipe gets no carriage-return noise)."""

    def __init__(self, what: str, stream=None) -> None:  # noqa: ANN001 - a text stream
        self.what, self.stream = what, stream or sys.stderr
        self.enabled = hasattr(self.stream, "isatty") and self.stream.isatty()
        self._last = 0.0
        self._shown = False

    def __call__(self, done: int, total: int) -> bool:
        now = time.monotonic()
        if self.enabled and (now - self._last >= 0.2 or done >= total):
            self._last = now
            pct = f" ({100 * done / total:.0f}%)" if total else ""
            self.stream.write(f"\r{self.what}: {done:,} / {total:,} messages{pct}")
            self.stream.flush()
            self._shown = True
        return True

    def close(self) -> None:
        if self._shown:
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False
