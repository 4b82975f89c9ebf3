"""``labelimg-rel stats``: what a dataset holds (exit 1 when an annotation file was unreadable)."""

from __future__ import annotations

import json
from collections.abc import Sequence

from ..stats import DatasetStats, dataset_stats
from .common import (
    EXIT_FOUND,
    EXIT_OK,
    add_pose_source_options,
    load_pose_arg,
    open_dataset,
    refuse_existing,
)
from .review import dataset_labels, dataset_parser


def _text(st: DatasetStats) -> list[str]:
    j = st.to_json()
    lines = [f"{st.images} images: {st.labelled} labelled, {st.verified} verified, "
             f"{st.with_issues} with issues, {len(st.unreadable)} unreadable",
             f"{j['boxes']} boxes, {j['relations']} relations; per labelled image: boxes "
             f"{j['boxes_per_image']['median']} median ({j['boxes_per_image']['min']}-"
             f"{j['boxes_per_image']['max']}), relations {j['relations_per_image']['median']} "
             f"median ({j['relations_per_image']['min']}-{j['relations_per_image']['max']})"]
    if st.poses_matched is not None:
        lines.append(f"poses matched: {st.poses_matched} of {st.images} images")
    lines.append("boxes per class:")
    lines += [f"  {n:6d}  {name}" for name, n in st.classes.most_common()]
    lines.append("relations per predicate:")
    lines += [f"  {n:6d}  {name}" for name, n in st.predicates.most_common()]
    tail = st.long_tail()
    if tail["head"] is not None:
        lines.append(f"predicate long tail: '{tail['head']}' is {tail['head_share']:.1%} of "
                     f"relations; {tail['for_50']} predicate(s) cover 50 %, {tail['for_90']} "
                     "cover 90 %")
    lines.append("relations per (subject, predicate, object):")
    lines += [f"  {n:6d}  {s} | {p} | {o}" for (s, p, o), n in st.triples.most_common()]
    lines += [f"unreadable: {reason}" for reason in st.unreadable]
    return lines


def cmd_stats(argv: Sequence[str]) -> int:
    p = dataset_parser("labelimg-rel stats", "Counts of images, boxes, relations and predicates.")
    p.add_argument("--poses", help="pose file or ROS bag: count the images with a matched pose")
    add_pose_source_options(p)
    p.add_argument("--json", action="store_true", help="print the counts as JSON")
    p.add_argument("--plot", metavar="OUT.png", help="write the counts as bar charts")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --plot file")
    a = p.parse_args(argv)
    labels = dataset_labels(a)
    dataset = open_dataset(a.image_dir, a.save_dir)
    if a.plot:
        refuse_existing([a.plot], a.overwrite, "plot file")
    poses = load_pose_arg(a.poses, a) if a.poses else None
    st = dataset_stats(dataset, labels, poses)
    if a.json:
        print(json.dumps(st.to_json(), indent=1))
    else:
        print("\n".join(_text(st)))
    if a.plot:
        from ..stats_plot import write_png

        write_png(st, a.plot)
        if not a.json:
            print(f"wrote {a.plot}")
    return EXIT_FOUND if st.unreadable else EXIT_OK
