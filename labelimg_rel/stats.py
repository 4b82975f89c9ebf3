"""Dataset statistics: what is labelled and verified, the class and predicate counts, and the
predicate long tail (the reason SGG papers report mean recall: a model that only ever says the
commonest predicate scores well on recall and learns nothing of the rest)."""

from __future__ import annotations

import statistics
from collections import Counter
from dataclasses import dataclass, field
from typing import Any

from .dataset import Dataset
from .errors import AnnotationFileError
from .model import LabelSet
from .pose_track import PoseTrack
from .review import review
from .sync import DEFAULT_TOLERANCE_MS, sync_images


@dataclass
class DatasetStats:
    images: int = 0
    labelled: int = 0
    verified: int = 0
    with_issues: int = 0
    unreadable: list[str] = field(default_factory=list)
    classes: Counter[str] = field(default_factory=Counter)
    predicates: Counter[str] = field(default_factory=Counter)
    triples: Counter[tuple[str, str, str]] = field(default_factory=Counter)
    boxes_per_image: list[int] = field(default_factory=list)  # labelled images only
    relations_per_image: list[int] = field(default_factory=list)
    poses_matched: int | None = None  # None: no pose file given

    def long_tail(self) -> dict[str, Any]:
        """How concentrated the predicates are: the head's share, and how many predicates it
        takes to cover half and 90 % of all relations."""
        total = sum(self.predicates.values())
        if not total:
            return {"relations": 0, "head": None, "head_share": 0.0, "for_50": 0, "for_90": 0}
        ordered = self.predicates.most_common()
        cover, running = {}, 0
        for rank, (_name, count) in enumerate(ordered, 1):
            running += count
            for share in (50, 90):
                if share not in cover and running * 100 >= share * total:
                    cover[share] = rank
        return {"relations": total, "head": ordered[0][0],
                "head_share": round(ordered[0][1] / total, 4), "for_50": cover[50],
                "for_90": cover[90]}

    def to_json(self) -> dict[str, Any]:
        def spread(values: list[int]) -> dict[str, float]:
            if not values:
                return {"min": 0, "median": 0, "mean": 0.0, "max": 0}
            return {"min": min(values), "median": statistics.median(values),
                    "mean": round(statistics.fmean(values), 3), "max": max(values)}

        return {
            "images": self.images, "labelled": self.labelled, "verified": self.verified,
            "with_issues": self.with_issues, "unreadable": len(self.unreadable),
            "boxes": sum(self.classes.values()), "relations": sum(self.predicates.values()),
            "classes": dict(self.classes.most_common()),
            "predicates": dict(self.predicates.most_common()),
            "triples": [{"subject": s, "predicate": p, "object": o, "count": n}
                        for (s, p, o), n in self.triples.most_common()],
            "boxes_per_image": spread(self.boxes_per_image),
            "relations_per_image": spread(self.relations_per_image),
            "predicate_long_tail": self.long_tail(),
            "poses_matched": self.poses_matched,
        }


def dataset_stats(dataset: Dataset, labels: LabelSet, poses: PoseTrack | None = None,
                  tolerance_ms: float = DEFAULT_TOLERANCE_MS) -> DatasetStats:
    """Read every annotation once; an unreadable one is counted and named, never fatal."""
    st = DatasetStats(images=len(dataset.images))
    for name in dataset.images:
        problems: list[tuple[str, str]] = []
        try:
            ann, _path = dataset.load(name, problems, remember=False)
        except AnnotationFileError as exc:
            st.unreadable.append(str(exc))
            continue
        if ann is None or (ann.is_empty() and not ann.verified):
            continue
        st.labelled += 1
        st.verified += ann.verified
        if review(ann, labels, problems):
            st.with_issues += 1
        st.boxes_per_image.append(len(ann.boxes))
        st.relations_per_image.append(len(ann.relations))
        st.classes.update(box.label for box in ann.boxes.values())
        for rel in ann.relations.values():
            s, o = ann.boxes[rel.subject_id].label, ann.boxes[rel.object_id].label
            st.predicates[rel.predicate] += 1
            st.triples[(s, rel.predicate, o)] += 1
    if poses is not None:
        result, _known = sync_images(dataset.images, poses, tolerance_ms=tolerance_ms)
        st.poses_matched = int(result.matched.sum())
    return st
