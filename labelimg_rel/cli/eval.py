"""``labelimg-rel eval``: score a scene-graph model's predictions against the folder's labels
as Scene-Graph-Benchmark does (see ``sgg_eval.py``), split into robot and other relations.

Exit codes: 0 scored; 1 scored, but some labelled frames were unreadable or the predictions
name images that are not in the folder (listed); 2 bad input.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence

import numpy as np

from ..effector import DEFAULT_ROBOT_LABEL
from ..predictions import PredictionSet, gc_paused, load_predictions
from ..predictions_labels import LabelReads
from ..sgg_eval import KS, MODES, SUBSETS, EvalRecord, Evaluation, Figures, evaluate
from .common import EXIT_FOUND, EXIT_OK, CliError, existing_file, open_dataset
from .review import add_effector_options, dataset_labels, dataset_parser, effector_from_args


def _pct(v: float | None) -> str:
    return "   -  " if v is None else f"{100 * v:5.1f}%"


def _figure_lines(title: str, f: Figures) -> list[str]:
    lines = [f"{title}: {f.relations} labelled relations in {f.images} images"]
    if not f.images:
        return lines
    for kind, label in (("gc", "R"), ("nogc", "ng-R")):
        lines.append(f"  {label + '@K':8s}" + "  ".join(f"@{k}: {_pct(f.recall[kind][k])}"
                                                      for k in KS))
    for kind, label in (("gc", "mR"), ("nogc", "ng-mR")):
        lines.append(f"  {label + '@K':8s}" + "  ".join(
            f"@{k}: {_pct(f.mean_recall[kind][k])} ({_pct(f.mean_recall_present[kind][k])} "
            "over labelled predicates)" if k == max(KS) else
            f"@{k}: {_pct(f.mean_recall[kind][k])}" for k in KS))
    return lines


def report_lines(ev: Evaluation, preds: PredictionSet) -> list[str]:
    lines = [f"predictions: {preds.summary()}",
             f"mode {ev.mode}, IoU >= {ev.iou}: {len(ev.results)} of {ev.labelled} labelled "
             f"frames scored; left out as SGB does: {ev.no_labelled_relations} without labelled "
             f"relations, {ev.no_predicted_relations} without predicted relations "
             f"({ev.not_predicted} not in the predictions)"]
    for subset, title in zip(SUBSETS, ("all relations", "involving the robot",
                                       "not involving the robot"), strict=True):
        lines += _figure_lines(title, ev.figures(subset))
    per = ev.figures("all").per_predicate["gc"]
    lines.append(f"per-predicate recall (graph constraint, @{KS[0]} / @{KS[1]} / @{KS[2]}):")
    for p in ev.predicates:
        lines.append(f"  {p:24s} " + " / ".join(_pct(per[p][k]) for k in KS))
    return lines


def per_image_lines(ev: Evaluation) -> list[str]:
    """Frames worst first (R@50, then R@100, then name), so review starts where it pays."""
    rows = sorted(ev.results, key=lambda r: (r.recall("gc", 50), r.recall("gc", 100), r.name))
    out = ["per image, worst first (R@20 / R@50 / R@100, labelled relations):"]
    out += [f"  {r.name}: " + " / ".join(_pct(r.recall("gc", k)) for k in KS)
            + f"  ({len(r.predicates)})" for r in rows]
    return out


def effector_distances(ev: Evaluation, preds: PredictionSet, sizes: dict[str, tuple[int, int]],
                       pixel, robot_label: str) -> dict:  # noqa: ANN001 - EffectorPixel
    """How far the best predicted robot box of each scored frame is from the projected end
    effector: the distance to the box (0 inside) and to its centre, in frame pixels."""
    to_box, to_centre, without = [], [], 0
    robot = preds.classes.index(robot_label) if robot_label in preds.classes else -1
    for r in ev.results:
        uv = pixel(r.name)
        raw = preds.images.get(r.name)
        if uv is None or raw is None:
            continue
        mine = np.flatnonzero(raw.box_labels == robot)
        if not len(mine):
            without += 1
            continue
        best = mine[np.argmax(raw.box_scores[mine])]
        x1, y1, x2, y2 = preds.frame_boxes(raw, *sizes[r.name])[best]
        dx, dy = max(x1 - uv[0], 0, uv[0] - x2), max(y1 - uv[1], 0, uv[1] - y2)
        to_box.append(float(np.hypot(dx, dy)))
        to_centre.append(float(np.hypot((x1 + x2) / 2 - uv[0], (y1 + y2) / 2 - uv[1])))

    def stats(v: list[float]) -> dict | None:
        return {"median": float(np.median(v)), "mean": float(np.mean(v)),
                "max": float(np.max(v))} if v else None

    return {"frames": len(to_box), "inside": sum(d == 0 for d in to_box),
            "frames_without_robot_box": without, "to_box_px": stats(to_box),
            "to_centre_px": stats(to_centre)}


def cmd_eval(argv: Sequence[str]) -> int:
    p = dataset_parser("labelimg-rel eval",
                       "Score a scene-graph model's predictions against the folder's labels as "
                       "Scene-Graph-Benchmark does: Recall@20/50/100 with and without the graph "
                       "constraint, mean recall and per-predicate recall, split into relations "
                       "that involve the robot and those that do not.")
    p.add_argument("--predictions", required=True,
                   help="SGB custom_prediction.json, labelimg-rel-predictions JSON or COCO "
                        "detection results")
    p.add_argument("--info", help="SGB custom_data_info.json (default: beside the predictions)")
    p.add_argument("--coco", help="the COCO file naming the images and categories of COCO "
                                  "detection results")
    p.add_argument("--mode", choices=MODES, default="sgdet",
                   help="sgdet: predicted boxes must overlap by IoU; sgcls: the model was given "
                        "the labelled boxes; predcls: boxes and their labels (default sgdet)")
    p.add_argument("--iou", type=float, default=0.5, help="box IoU to match (default 0.5)")
    p.add_argument("--json", action="store_true", help="print the figures as JSON")
    p.add_argument("--per-image", action="store_true", help="list frames, worst first")
    p.add_argument("--sgb-min-size", type=int, default=600,
                   help="SGB's INPUT.MIN_SIZE_TEST (its boxes are in that resized image; "
                        "default %(default)s)")
    p.add_argument("--sgb-max-size", type=int, default=1000,
                   help="SGB's INPUT.MAX_SIZE_TEST (default %(default)s)")
    add_effector_options(p)
    a = p.parse_args(argv)
    if not 0 < a.iou <= 1:
        raise CliError("--iou must be in (0, 1]")
    labels = dataset_labels(a)
    dataset = open_dataset(a.image_dir, a.save_dir)
    existing_file(a.predictions, "--predictions")
    reads = LabelReads(dataset)  # a worker reads the labels while the predictions parse
    try:
        preds = load_predictions(a.predictions, dataset.images, labels, a.info or a.coco,
                                 a.sgb_min_size, a.sgb_max_size)
        pixel = effector_from_args(a, dataset.images)
    except BaseException:
        reads.close()
        raise
    frames, unreadable, sizes = [], [], {}
    with gc_paused():  # tens of thousands of small objects kept: no collector passes
        # Boxes and relations straight from the tree (eval_labels), with the reader's
        # verdicts (a file it refuses is refused here too).
        for name, (rec, error, _notes) in zip(dataset.images, reads.results(), strict=True):
            if error is not None:
                unreadable.append(error)
            elif isinstance(rec, EvalRecord):
                frames.append((name, rec))
                sizes[name] = (rec.width, rec.height)
        for label in dict.fromkeys(lab for _n, rec in frames for lab in rec.labels):
            labels.add_class(label)  # in order of first appearance, each name once
        for predicate in dict.fromkeys(p for _n, rec in frames for p in rec.predicates):
            labels.add_predicate(predicate)
        ev = evaluate(frames, preds, labels.predicates, a.mode, a.iou,
                      a.robot_label or DEFAULT_ROBOT_LABEL)
    effector = effector_distances(ev, preds, sizes, pixel, a.robot_label) if pixel else None
    if a.json:
        out = ev.to_json()
        out["predictions"] = {"format": preds.fmt, "images": len(preds), "missing_images":
                              preds.missing, "unknown_labels": preds.unknown_classes,
                              "unknown_predicates": preds.unknown_predicates}
        out["unreadable"] = unreadable
        if effector is not None:
            out["effector"] = effector
        if a.per_image:
            out["per_image"] = [{"image": r.name, "relations": len(r.predicates),
                                 **{f"R@{k}": r.recall("gc", k) for k in KS}}
                                for r in sorted(ev.results, key=lambda r: (
                                    r.recall("gc", 50), r.recall("gc", 100), r.name))]
        print(json.dumps(out, indent=1))
    else:
        lines = report_lines(ev, preds)
        if effector is not None:
            d = effector["to_centre_px"]
            lines.append(f"robot boxes vs projected end effector: {effector['frames']} frames, "
                         f"{effector['inside']} holding it"
                         + (f"; centre distance median {d['median']:.1f} px, mean "
                            f"{d['mean']:.1f}, max {d['max']:.1f}" if d else ""))
        if a.per_image:
            lines += per_image_lines(ev)
        print("\n".join(lines))
    for reason in unreadable:
        print(f"unreadable: {reason}", file=sys.stderr)
    return EXIT_FOUND if unreadable or preds.missing else EXIT_OK
