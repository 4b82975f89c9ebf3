"""Where the robot acts in the image: its synced pose projected through the camera. The SRI-Graph
point: the arm's box centre is not where the end effector is, so relations of the robot follow
the projected end effector when a camera and poses are known."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .camera import Camera
from .model import ImageAnnotation, LabelSet
from .pose_track import PoseTrack
from .spatial import pairs_from_codes, point_predicate_codes, spatial_names
from .sync import DEFAULT_TOLERANCE_MS, sync_images

DEFAULT_ROBOT_LABEL = "robot manipulator"
EDGE_FRACTION = 0.125  # an end effector this near a box edge (of the box's size) ends the arm
EffectorPixel = Callable[[str], "tuple[float, float] | None"]  # image name -> (u, v) or None


def effector_pixels(names: list[str], track: PoseTrack, camera: Camera,
                    tolerance_ms: float = DEFAULT_TOLERANCE_MS, offset_ms: float = 0.0,
                    interpolate: bool = False, max_gap_ms: float | None = None
                    ) -> EffectorPixel:
    """Image name -> the end effector's pixel, or None (no pose in tolerance, behind camera)."""
    res, _known = sync_images(names, track, None, tolerance_ms, offset_ms, interpolate,
                              max_gap_ms)
    uv = camera.project(np.asarray(res.xyz, dtype=np.float64))
    row = {name: i for i, name in enumerate(names)}

    def pixel(name: str) -> tuple[float, float] | None:
        i = row.get(name)
        if i is None or not res.matched[i] or not np.isfinite(uv[i]).all():
            return None
        return float(uv[i, 0]), float(uv[i, 1])

    return pixel


def reference_points(ann: ImageAnnotation, robot_label: str = DEFAULT_ROBOT_LABEL,
                     effector: tuple[float, float] | None = None) -> np.ndarray:
    """(N, 2) points in box order: box centres, the robot's replaced by its end effector."""
    boxes = list(ann.boxes.values())
    points = np.array([b.center for b in boxes], dtype=np.float64).reshape(-1, 2)
    if effector is not None:
        for i, box in enumerate(boxes):
            if box.label == robot_label:
                points[i] = effector
    return points


def suggest_with_effector(ann: ImageAnnotation, robot_label: str = DEFAULT_ROBOT_LABEL,
                          effector: tuple[float, float] | None = None,
                          labels: LabelSet | None = None) -> list[tuple[int, str, int]]:
    """(subject, predicate, object) for every ordered pair without a relation yet, with the
    predicate spelled as in ``labels``' predicate set; a pair whose geometric predicate the set
    lacks gets none (as :func:`labelimg_rel.spatial.suggest_missing`)."""
    boxes = list(ann.boxes.values())
    names = spatial_names(labels)
    if len(boxes) < 2 or not names.spelling:
        return []
    codes = point_predicate_codes(reference_points(ann, robot_label, effector))
    return pairs_from_codes(codes, [b.id for b in boxes], names, ann.related_pairs())


def follow_effector(rect: tuple[int, int, int, int], there: tuple[float, float],
                    here: tuple[float, float], width: int, height: int
                    ) -> tuple[int, int, int, int]:
    """The robot box carried to a frame whose end effector moved from ``there`` to ``here``.

    An arm's box spans its fixed base and its end effector, which then sits at one of its
    edges: on each axis where it does (within EDGE_FRACTION of the box's size), that edge
    follows it and the far edge (the base) stays. Where the end effector is well inside (a box
    around the gripper alone) the box moves whole. Moving the whole box always left it 30-46 px
    off the demo's arm at 1920x1080 (this: under 1 px).
    """
    out = list(rect)
    for ax, size in ((0, width), (1, height)):
        lo, hi, d = rect[ax], rect[ax + 2], here[ax] - there[ax]
        f = (there[ax] - lo) / (hi - lo) if hi > lo else 0.5
        if f < EDGE_FRACTION:
            new = sorted((lo + d, hi))
        elif f > 1 - EDGE_FRACTION:
            new = sorted((lo, hi + d))
        else:
            d = min(max(d, -lo), size - hi)  # the whole box stays inside the image
            new = [lo + d, hi + d]
        a = int(round(min(max(new[0], 0), size - 1)))
        out[ax], out[ax + 2] = a, max(a + 1, int(round(min(max(new[1], 0), size))))
    return out[0], out[1], out[2], out[3]
