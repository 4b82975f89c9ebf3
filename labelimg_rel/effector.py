"""Where the robot acts in the image: its synced pose projected through the camera. The SRI-Graph
point: the arm's box centre is not where the end effector is, so relations of the robot follow
the projected end effector when a camera and poses are known."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .camera import Camera
from .model import ImageAnnotation, LabelSet
from .pose_track import PoseTrack
from .spatial import in_set, pairs_from_matrix, point_predicate_matrix, spatial_names
from .sync import DEFAULT_TOLERANCE_MS, sync_images

DEFAULT_ROBOT_LABEL = "robot manipulator"
EffectorPixel = Callable[[str], "tuple[float, float] | None"]  # image name -> (u, v) or None


def effector_pixels(names: list[str], track: PoseTrack, camera: Camera,
                    tolerance_ms: float = DEFAULT_TOLERANCE_MS, offset_ms: float = 0.0,
                    interpolate: bool = False) -> EffectorPixel:
    """Image name -> the end effector's pixel, or None (no pose in tolerance, behind camera)."""
    res, _known = sync_images(names, track, None, tolerance_ms, offset_ms, interpolate)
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
    mat = in_set(point_predicate_matrix(reference_points(ann, robot_label, effector)), names)
    return pairs_from_matrix(mat, [b.id for b in boxes], ann.related_pairs())
