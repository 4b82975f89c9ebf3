"""``labelimg-rel check`` (exit 1 when any issue is found) and ``labelimg-rel suggest``."""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from collections.abc import Sequence

from ..camera_io import load_camera
from ..dataset import SAVE_FORMATS, Dataset
from ..effector import DEFAULT_ROBOT_LABEL, EffectorPixel, effector_pixels, suggest_with_effector
from ..errors import AnnotationFileError
from ..format_names import canonical_format
from ..limits import pairwise_refusal
from ..model import LabelSet
from ..paths import load_label_set
from ..relations_lost import find_relations_lost
from ..review import Issue, label_set_notes, review
from ..spatial import suggestion_note
from .common import (
    CLASSES_HELP,
    EXIT_FOUND,
    EXIT_OK,
    INVERSES_HELP,
    PREDICATES_HELP,
    CliError,
    Parser,
    add_pose_source_options,
    add_sync_options,
    check_max_gap,
    existing_file,
    load_pose_arg,
    open_dataset,
)


def dataset_parser(prog: str, description: str) -> Parser:
    p = Parser(prog=prog, description=description)
    p.add_argument("image_dir", help="folder of images (annotations beside them or --save-dir)")
    p.add_argument("--save-dir", help="annotation folder (default: beside the images)")
    p.add_argument("--classes", help=CLASSES_HELP)
    p.add_argument("--predicates", help=PREDICATES_HELP)
    p.add_argument("--inverses", help=INVERSES_HELP)
    return p


def add_effector_options(p: argparse.ArgumentParser) -> None:
    """--poses/--camera (the robot at its projected end effector) and the pose sync options."""
    p.add_argument("--poses", help="pose file or ROS bag (with --camera: robot relations "
                                   "follow the pose)")
    add_pose_source_options(p)
    p.add_argument("--camera", help="camera.json or camera_info + transform")
    p.add_argument("--robot-label", default=DEFAULT_ROBOT_LABEL,
                   help="the class of the robot's box (default '%(default)s')")
    add_sync_options(p)


def effector_from_args(a: argparse.Namespace, names: list[str]) -> EffectorPixel | None:
    if a.poses is None and a.camera is None:
        return None
    if a.poses is None or a.camera is None:
        raise CliError("--poses and --camera go together (the robot is placed at its "
                       "projected end effector)")
    if not (0 < a.tolerance_ms < math.inf) or not math.isfinite(a.offset_ms):
        raise CliError("--tolerance-ms must be a positive number and --offset-ms finite")
    check_max_gap(a.max_gap_ms)
    camera = load_camera(existing_file(a.camera, "--camera"))
    track = load_pose_arg(a.poses, a)
    return effector_pixels(names, track, camera, a.tolerance_ms, a.offset_ms, a.interpolate,
                           a.max_gap_ms)


def dataset_labels(a: argparse.Namespace) -> LabelSet:
    return load_label_set(existing_file(a.classes, "--classes"),
                          existing_file(a.predicates, "--predicates"),
                          existing_file(a.inverses, "--inverses"))


def check_dataset(dataset: Dataset, labels: LabelSet, geometry: bool = False,
                  pixel: EffectorPixel | None = None,
                  robot_label: str = DEFAULT_ROBOT_LABEL
                  ) -> list[tuple[str, str | None, list[Issue]]]:
    """(image, annotation path, issues) for every image that has an annotation file; with
    ``pixel`` (poses + camera) also pose_mismatch, and geometry with the robot at its end
    effector."""
    out: list[tuple[str, str | None, list[Issue]]] = []
    for name in dataset.images:
        problems: list[tuple[str, str]] = []
        try:
            ann, path = dataset.load(name, problems, remember=False)
        except AnnotationFileError as exc:
            out.append((name, exc.path, [Issue("unreadable", exc.reason)]))
            continue
        if ann is None:
            if problems:  # a reference JSON holding only other images' entries
                out.append((name, path, [Issue(kind, message) for kind, message in problems]))
            continue
        issues = review(ann, labels, problems, geometry,
                        pixel(name) if pixel is not None else None, robot_label)
        lost = find_relations_lost(ann, path, None, [dataset.image_dir], name) \
            if path is not None else None
        if lost is not None:
            issues.append(Issue("relations_lost", lost.message(),
                                box_ids=[m.current_id for m in lost.matches
                                         if m.previous_id is not None]))
        out.append((name, path, issues))
    return out


def cmd_check(argv: Sequence[str]) -> int:
    p = dataset_parser("labelimg-rel check", "List every consistency issue; exit 1 if any.")
    p.add_argument("--geometry", action="store_true",
                   help="also flag predicates that disagree with the box layout")
    p.add_argument("--json", action="store_true", help="print the issues as JSON")
    add_effector_options(p)
    a = p.parse_args(argv)
    labels = dataset_labels(a)
    dataset = open_dataset(a.image_dir, a.save_dir)
    results = check_dataset(dataset, labels, a.geometry, effector_from_args(a, dataset.images),
                            a.robot_label)
    total = sum(len(issues) for _, _, issues in results)
    kinds = Counter(i.kind for _, _, issues in results for i in issues)
    notes = label_set_notes(labels)
    if a.json:
        print(json.dumps({"issues": total, "notes": notes, "relations_from_labels": {
            "resolved": kinds["resolved"], "ambiguous": kinds["ambiguous"],
            "unresolved": kinds["unresolved"]}, "files": [
            {"image": name, "annotation": path, "issues": [i.to_json() for i in issues]}
            for name, path, issues in results if issues]}, indent=1))
    else:
        for note in notes:
            print(f"note: {note}")
        for name, path, issues in results:
            for issue in issues:
                rels = f" [relation {', '.join(map(str, issue.relation_ids))}]" \
                    if issue.relation_ids else ""
                print(f"{path or name}: {issue.kind}: {issue.message}{rels}")
        files = sum(1 for _, _, issues in results if issues)
        print(f"{total} issue(s) in {files} of {len(results)} annotated file(s)")
        if kinds["resolved"] or kinds["ambiguous"] or kinds["unresolved"]:
            print(f"relations named by label: {kinds['resolved']} resolved by geometry, "
                  f"{kinds['ambiguous']} still ambiguous, {kinds['unresolved']} unresolved")
    return EXIT_FOUND if total else EXIT_OK


def cmd_suggest(argv: Sequence[str]) -> int:
    p = dataset_parser("labelimg-rel suggest",
                        "Fill ordered box pairs that have no relation with the geometric "
                        "predicate, spelled as in the predicate set (--predicates); pairs whose "
                        "predicate the set lacks get none. Existing relations are never "
                        "changed.")
    p.add_argument("--write", action="store_true", help="write the files (default: dry run)")
    p.add_argument("--format", choices=SAVE_FORMATS, default="voc", type=canonical_format,
                   help="save as VOC + relations (default) or in the reference tool's JSON")
    add_effector_options(p)
    a = p.parse_args(argv)
    labels = dataset_labels(a)
    note = suggestion_note(labels)
    if note is not None:
        print(f"note: {note}")
    dataset = open_dataset(a.image_dir, a.save_dir, a.format)
    dataset.writer = "suggest"
    pixel = effector_from_args(a, dataset.images)
    added = files = unreadable = unwritten = crowded = 0
    for name in dataset.images:
        try:
            ann, _path = dataset.load(name)
        except AnnotationFileError as exc:
            print(f"skipped: {exc}")
            unreadable += 1
            continue
        if ann is None or not ann.boxes:
            continue
        too_many = pairwise_refusal(len(ann.boxes))
        if too_many is not None:
            print(f"skipped: {dataset.save_path(name)}: {too_many}")
            crowded += 1
            continue
        missing = suggest_with_effector(ann, a.robot_label,
                                        pixel(name) if pixel is not None else None, labels)
        if not missing:
            continue
        for s, pred, o in missing:
            ann.add_relation(s, pred, o)
        if a.write:
            try:
                dataset.save(name, ann)
            except AnnotationFileError as exc:  # read-only, changed meanwhile, disk full
                print(f"not written: {exc}")
                unwritten += 1
                continue
            print(f"wrote: {dataset.save_path(name)}: +{len(missing)} relation(s)")
            for warning in dataset.new_warnings(name, ann):
                print(f"note: {dataset.save_path(name)}: {warning}")
        added += len(missing)
        files += 1
    verb = "added" if a.write else "would add"
    print(f"{verb} {added} relation(s) to {files} file(s); {unreadable} unreadable skipped"
          + (f"; {crowded} with too many boxes skipped" if crowded else "")
          + (f"; {unwritten} file(s) not written" if a.write else ""))
    return EXIT_FOUND if unreadable or unwritten or crowded else EXIT_OK
