"""Command line: ``labelimg-rel`` opens the window; subcommands work on folders without a GUI.

Exit codes: 0 success, 1 the command ran but found or skipped something (documented per
command), 2 bad arguments or unreadable input (one line on stderr says why).
"""

from __future__ import annotations

import argparse
import codecs
import difflib
import os
import sys
from collections.abc import Callable, Sequence

from .. import __version__
from ..atomic import sweep_folders
from ..dataset import load_annotation, natural_key
from ..dataset_saving import write_annotation
from ..errors import AnnotationFileError
from ..format_names import REFERENCE, VOC, canonical_format
from ..label_resolution import is_resolved_flag
from ..locked_write import UNCHECKED
from ..model import ImageAnnotation
from ..reference_entries import rounding_notes
from ..review import FlagCounts
from .bags import cmd_extract
from .calibrate import cmd_calibrate
from .common import (
    CLASSES_HELP,
    EXIT_BAD_INPUT,
    EXIT_FOUND,
    EXIT_OK,
    PREDICATES_HELP,
    CliError,
    Parser,
    existing_dir,
    existing_file,
    refuse_existing,
)
from .eval import cmd_eval
from .history import cmd_history
from .poses import cmd_poses
from .propagate import cmd_propagate
from .review import cmd_check, cmd_suggest
from .stats import cmd_stats
from .vg import cmd_export, cmd_import
from .yolo import YOLO, load_yolo, yolo_source, yolo_target


def _gui_parser() -> argparse.ArgumentParser:
    p = Parser(
        prog="labelimg-rel",
        description="Annotate boxes and <subject, predicate, object> relations in robot scenes.",
        epilog="subcommands (labelimg-rel COMMAND --help for each): "
               + ", ".join(sorted(COMMANDS)),
    )
    p.add_argument("--version", action="version", version=f"labelimg-rel {__version__}")
    p.add_argument("image_dir", nargs="?", help="folder of images to open")
    p.add_argument("class_file", nargs="?", help="predefined classes, one a line (as --classes)")
    p.add_argument("save_dir_pos", nargs="?", metavar="save_dir",
                   help="where annotations go (as --save-dir)")
    p.add_argument("--classes", help=CLASSES_HELP)
    p.add_argument("--predicates", help=PREDICATES_HELP)
    p.add_argument("--save-dir", help="annotation folder (default: beside each image)")
    p.add_argument("--poses", help="robot pose file or ROS bag to sync with the images")
    p.add_argument("--topic", help="ROS bag: the pose topic (asked for when the bag has several)")
    p.add_argument("--frame", help="ROS bag tf: the child frame to follow")
    p.add_argument("--predictions", help="a model's predictions to review (SGB "
                                         "custom_prediction.json or labelimg-rel JSON)")
    p.add_argument("--demo", action="store_true",
                   help="build the sample dataset in your user data folder and open it")
    return p


def _cmd_demo(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel demo", description="Write the sample robot-feeding dataset.")
    p.add_argument("out", help="output folder")
    p.add_argument("-n", type=int, default=12, help="number of frames (default 12)")
    p.add_argument("--width", type=int, default=1920, help="frame width in pixels (default 1920)")
    p.add_argument("--height", type=int, default=1080,
                   help="frame height in pixels (default 1080)")
    a = p.parse_args(argv)
    if not (1 <= a.n <= 100_000 and 64 <= a.width <= 8192 and 64 <= a.height <= 8192):
        raise CliError("need 1 <= -n <= 100000 and a frame from 64x64 to 8192x8192")
    from ..demo import write_demo

    paths = write_demo(a.out, a.n, a.width, a.height)
    print(f"wrote {a.n} frames to {paths['images']}, labels to {paths['labels']}, "
          f"poses to {paths['poses']}, camera to {paths['camera']}")
    return EXIT_OK


def annotation_files(folder: str) -> list[str]:
    existing_dir(folder, "source folder")
    with os.scandir(folder) as it:
        names = [e.name for e in it if not e.name.startswith(".")
                 and os.path.splitext(e.name)[1].lower() in (".xml", ".json") and _is_file(e)]
    return [os.path.join(folder, n) for n in sorted(names, key=natural_key)]


def _is_file(entry: os.DirEntry[str]) -> bool:
    try:
        return entry.is_file()
    except OSError:  # a symlink loop or a vanished file
        return False


def _cmd_convert(argv: Sequence[str]) -> int:
    p = Parser(prog="labelimg-rel convert",
                description="Convert a folder of annotation files (VOC .xml, reference .json). "
                            "Exit 0 when all converted, 1 when some were skipped (each "
                            "listed), 2 when none could be read or the output would replace "
                            "existing files without --overwrite.")
    p.add_argument("src_dir", help="folder of .xml / .json annotation files")
    p.add_argument("--to", required=True, choices=(VOC, REFERENCE, YOLO), type=canonical_format,
                   help="voc: VOC + relations .xml; reference: the reference tool's .json "
                        "(createml-rel is accepted too); yolo: LabelImg's .txt + classes.txt "
                        "(boxes only: relations are not written, each file says how many)")
    p.add_argument("--from", dest="source", choices=(YOLO,),
                   help="yolo: read the folder's YOLO .txt files (default: .xml / .json)")
    p.add_argument("--classes", help="class names, one a line: the YOLO class index order "
                                     "(default: classes.txt of the YOLO folder)")
    p.add_argument("-o", "--out", required=True, help="output folder")
    p.add_argument("--images", help="image folder (the reference format needs image sizes)")
    p.add_argument("--overwrite", action="store_true",
                   help="replace files that already exist in the output folder")
    a = p.parse_args(argv)
    yolo_in = yolo_source(a.src_dir, a.classes) if a.source == YOLO else None
    files = yolo_in[0] if yolo_in else annotation_files(a.src_dir)
    if not files:
        raise CliError(f"{a.src_dir}: no "
                       + ("YOLO .txt" if yolo_in else ".xml or .json annotation") + " files")
    if os.path.realpath(a.out) == os.path.realpath(a.src_dir):
        raise CliError("output folder must differ from the source folder")
    if os.path.exists(a.out) and not os.path.isdir(a.out):
        raise CliError(f"{a.out}: is a file, expected a folder")
    image_dirs = [existing_dir(a.images, "--images")] if a.images else []
    ext = {VOC: ".xml", REFERENCE: ".json", YOLO: ".txt"}[a.to]
    targets: dict[str, str] = {}  # source -> output file; a.xml and a.json would collide
    collisions = []
    for path in sorted(files, key=lambda f: not f.lower().endswith(".xml")):  # VOC wins
        target = os.path.join(a.out, os.path.splitext(os.path.basename(path))[0] + ext)
        if target in targets.values():
            collisions.append(path)
        else:
            targets[path] = target
    yolo_out = yolo_target(a, yolo_in[1] if yolo_in else None)
    refuse_existing(list(targets.values()) + ([yolo_out.classes_path] if yolo_out else []),
                    a.overwrite)
    ok = bad = unwritten = boxes = rels = 0
    flagged: list[str] = []
    counts = FlagCounts()
    sweep_folders(a.out)
    for path in collisions:
        print(f"error: {path}: another source file has the same name; skipped", file=sys.stderr)
        bad += 1
    for path, target in targets.items():
        try:
            notes: list[str] = []
            ann = (load_yolo(path, yolo_in[1], image_dirs) if yolo_in
                   else load_annotation(path, image_dirs, notes=notes))
            for note in notes:
                print(f"note: {path}: {note}")
        except AnnotationFileError as exc:
            print(f"error: {exc}", file=sys.stderr)
            bad += 1
            continue
        try:
            if yolo_out:
                yolo_out.write(target, ann, a.overwrite)
            else:
                _write_converted(ann, target, a.overwrite)
        except AnnotationFileError as exc:  # our write failed or lost, not the source's read
            print(f"not written: {exc} (converted from {path}; fix the output folder and run "
                  "again)", file=sys.stderr)
            unwritten += 1
            continue
        for note in rounding_notes(ann, "voc") if a.to == "voc" else []:
            print(f"note: {target}: {note}")
        ok += 1
        boxes += len(ann.boxes)
        rels += len(ann.relations)
        if not yolo_out:  # YOLO writes no relation, so none of them is flagged there
            flagged.extend(describe_flags(path, ann))
            counts.add(ann)
    if yolo_out and ok:
        yolo_out.finish()
    for line in flagged:
        print(line)
    detail = f" ({counts.summary()})" if counts.total else ""
    written = (f"{rels} relations not kept: YOLO has no relations" if yolo_out and rels
               else "0 relations" if yolo_out else f"{rels} relations, {len(flagged)} "
               f"flagged{detail}")
    print(f"converted {ok} file(s) to {a.to} in {a.out}: {boxes} boxes, {written}, "
          f"{bad} unreadable" + (f", {unwritten} not written" if unwritten else ""))
    if (bad or unwritten) and not ok:  # a failure: the last line says so, as every exit 2
        raise CliError(f"{a.out}: nothing converted ({bad} unreadable, {unwritten} not "
                       "written)")
    return EXIT_FOUND if bad or unwritten else EXIT_OK


def describe_flags(path: str, ann: ImageAnnotation) -> list[str]:
    """Human lines for every relation that needs review: placed by geometry (``resolved``),
    ambiguous, or unresolved; the kind leads so each can be grepped."""
    out = []
    for rel in ann.relations.values():
        if rel.flag:
            s, o = ann.boxes[rel.subject_id], ann.boxes[rel.object_id]
            kind = "resolved" if is_resolved_flag(rel.flag) else "ambiguous"
            out.append(f"flagged {path}: {kind}: relation #{rel.id} <{s.label} #{s.id}, "
                       f"{rel.predicate}, {o.label} #{o.id}>: {rel.flag}")
    for un in ann.unresolved:
        out.append(f"flagged {path}: unresolved: <{un.subject_label}, {un.predicate}, "
                   f"{un.object_label}>: {un.reason}")
    return out


def _write_converted(ann: ImageAnnotation, target: str, overwrite: bool) -> None:
    """The converted file, in the format its extension names, through the locked writer: without
    --overwrite the target must still not exist when it is written."""
    write_annotation(target, ann, "convert", UNCHECKED if overwrite else None, whole_file=True)


COMMANDS: dict[str, Callable[[Sequence[str]], int]] = {
    "demo": _cmd_demo,
    "convert": _cmd_convert,
    "poses": cmd_poses,
    "export": cmd_export,
    "import": cmd_import,
    "check": cmd_check,
    "suggest": cmd_suggest,
    "stats": cmd_stats,
    "propagate": cmd_propagate,
    "extract": cmd_extract,
    "calibrate": cmd_calibrate,
    "eval": cmd_eval,
    "history": cmd_history,
}


def _run_gui(argv: Sequence[str]) -> int:
    a = _gui_parser().parse_args(argv)
    if a.image_dir is not None:
        existing_dir(a.image_dir, "image folder")
    if a.save_dir or a.save_dir_pos:
        existing_dir(a.save_dir or a.save_dir_pos, "save dir")
    existing_file(a.classes or a.class_file, "class file")
    existing_file(a.predicates, "--predicates")
    existing_file(a.predictions, "--predictions")
    _check_window_poses(a)
    from ..gui.app import run_app

    return run_app(
        image_dir=a.image_dir,
        classes_file=a.classes or a.class_file,
        predicates_file=a.predicates,
        save_dir=a.save_dir or a.save_dir_pos,
        poses_file=a.poses,
        demo=a.demo,
        pose_pick={k: v for k, v in (("topic", a.topic), ("frame", a.frame)) if v},
        predictions=a.predictions,
    )


def _check_window_poses(a: argparse.Namespace) -> None:
    """Refuse before a window opens what it could only report later: a missing pose source,
    and a topic or frame for something that is not a bag."""
    if a.poses is not None and not os.path.exists(a.poses):
        raise CliError(f"--poses {a.poses}: no such file or bag")
    if a.topic or a.frame:
        from ..formats.pose_sources import is_bag

        if a.poses is None or not is_bag(a.poses):
            raise CliError("--topic and --frame pick within a ROS bag given with --poses")


def _replace_unencodable(exc: UnicodeError) -> tuple[str | bytes, int]:
    """A file name that is not valid UTF-8 (kept by Python as lone surrogates) prints as
    replacement characters instead of aborting the command; the name itself stays usable.
    (The UTF-8 encoder takes only ASCII text or bytes back from a handler.)"""
    if not isinstance(exc, UnicodeEncodeError):
        raise exc
    mark = "\ufffd".encode(exc.encoding, "replace") if exc.encoding else b"?"
    return mark * (exc.end - exc.start), exc.end


codecs.register_error("labelimg-rel-replace", _replace_unencodable)


def _tolerant_output() -> None:
    """stdout/stderr never raise on a name they cannot encode (``PYTHONIOENCODING=utf-8`` is
    strict, and so is a pipe under the C locale)."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None and getattr(stream, "errors", "") == "strict":
            reconfigure(errors="labelimg-rel-replace")
def _refuse_unknown_command(args: Sequence[str]) -> None:
    """A first word that is neither a command nor an existing path (nor path-like) is a typo of a
    command, not an image folder: say so, with the nearest command and the list."""
    word = args[0] if args else ""
    if not word or word.startswith("-") or os.path.exists(word) or "/" in word \
            or os.sep in word:
        return
    close = difflib.get_close_matches(word, COMMANDS, n=1, cutoff=0.6)
    hint = f" (did you mean {close[0]}?)" if close else ""
    raise CliError(f"unknown command {word!r}{hint}; commands: {', '.join(sorted(COMMANDS))}"
                   " (or an image folder to open in the window)")


def _help(args: Sequence[str]) -> int:
    """``labelimg-rel help [COMMAND ...]``: the same text as ``--help`` (it said "unknown
    command 'help'")."""
    if args and args[0] in COMMANDS:
        return COMMANDS[args[0]]([*args[1:], "--help"])
    if args:
        _refuse_unknown_command(args[:1])
        raise CliError(f"help: {args[0]} is no command (labelimg-rel --help lists them)")
    _gui_parser().print_help()
    return EXIT_OK


def _silence_stdout() -> None:
    """Point stdout at /dev/null so the interpreter's final flush into the closed pipe does not
    print 'Exception ignored … BrokenPipeError' (the recipe of Python's signal docs)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):  # a stdout without a file descriptor
        pass


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    _tolerant_output()
    try:
        if args and args[0] in COMMANDS:
            return COMMANDS[args[0]](args[1:])
        if args and args[0] == "help":  # what a newcomer types: `help`, `help export`
            return _help(args[1:])
        _refuse_unknown_command(args)
        return _run_gui(args)
    except CliError as exc:
        print(f"labelimg-rel: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except AnnotationFileError as exc:
        print(f"labelimg-rel: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # `| head` stopped reading: nothing to say, to anyone
        _silence_stdout()
        return EXIT_FOUND
    except OSError as exc:  # what the core did not already name: still one line, no traceback
        where = f"{exc.filename}: " if exc.filename else ""
        print(f"labelimg-rel: {where}{exc.strerror or exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
