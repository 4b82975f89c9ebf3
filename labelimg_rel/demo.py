"""The bundled sample: a robot-feeding scene drawn with Pillow, with poses and mixed labels.

Layout of ``OUT``::

    images/<stamp_ns>.jpg     frames at 5 Hz, file name = capture time in nanoseconds
    labels/<stamp_ns>.json    frames 0, 4, 8, ...: reference LabelImg-Rel JSON (as 3DRF-Pos ships)
    labels/<stamp_ns>.xml     frames 1, 5, ...: our VOC + relations; frames 2, 6, ...: boxes only
    truth/<stamp_ns>.xml      every frame's true boxes and all 12 relations (for measuring)
    poses.csv                 `rostopic echo -p` PoseStamped of the end effector at 100 Hz
    camera.json               the camera that maps those positions to the drawn pixels

Frames 3, 7, ... are unlabelled. One VOC frame carries a deliberately wrong predicate so the
review tools have something to find (`MISLABELLED_FRAME`). The true relations of the robot use
its end effector, not the centre of its box (the arm's box is large): the SRI-Graph point that
the robot's own position decides such relations, and the reason box geometry alone is not
always right.
"""

from __future__ import annotations

import io
import math
import os
import random
import shutil
import tempfile

import numpy as np
from PIL import Image, ImageDraw

from .atomic import atomic_write_bytes, atomic_write_text, make_dirs, new_dir_mode
from .camera import Camera
from .camera_io import save_camera
from .errors import AnnotationFileError, RefusedError
from .folder_swap import replace_folder
from .formats.reference import write_reference
from .formats.voc import write_voc
from .model import ImageAnnotation, RobotPosition
from .spatial import DEFAULT_INVERSES, centres, point_predicate_matrix
from .staged_writes import partial_prefix, sweep_stale_partials

START_NS = 1_650_000_000_000_000_000
FRAME_PERIOD_NS = 200_000_000
POSE_PERIOD_NS = 10_000_000
MISLABELLED_FRAME = 1
CONTAINERS = (("red container", (200, 40, 40)), ("orange container", (235, 140, 30)),
              ("yellow container", (230, 210, 40)))


def demo_camera(width: int, height: int) -> Camera:
    """The demo's camera: in front of the table, above it, looking down at the containers."""
    centre, target = np.array([0.5, -1.5, 0.9]), np.array([0.5, 0.0, 0.15])
    z = (target - centre) / np.linalg.norm(target - centre)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    R = np.stack([x, np.cross(z, x), z])
    K = np.array([[width, 0.0, width / 2], [0.0, width, height / 2], [0.0, 0.0, 1.0]])
    return Camera.from_krt(K, R, -R @ centre, image_size=(width, height), source="demo")


def _effector_xyz(t: float) -> tuple[float, float, float]:
    """End effector in the robot base frame (m): a sweep across the table while it reaches in
    and out and dips up and down, so even the default 12 frames (2.4 s) span all three
    directions and calibrate from them (a flatter sweep gave coplanar positions: refused)."""
    return (round(0.5 + 0.3 * math.sin(t * 0.9), 4),
            round(0.05 + 0.1 * math.sin(t * 2.3 + 1.0), 4),
            round(0.35 + 0.08 * math.sin(t * 3.1 + 2.0), 4))


def _effector_px(camera: Camera, t: float) -> tuple[float, float]:
    u, v = camera.project(np.array([_effector_xyz(t)]))[0]
    return float(u), float(v)


def _draw_frame(rng: random.Random, t: float, width: int, height: int, camera: Camera
                ) -> tuple[Image.Image, list[tuple[str, tuple[int, int, int, int]]]]:
    img = Image.new("RGB", (width, height), (205, 210, 215))
    draw = ImageDraw.Draw(img)
    table_top = int(height * 0.55)
    draw.rectangle((0, table_top, width, height), fill=(150, 110, 75))
    boxes = []
    cw, ch = int(width * 0.12), int(height * 0.14)
    for k, (label, colour) in enumerate(CONTAINERS):
        cx = int(width * (0.25 + 0.25 * k)) + rng.randint(-4, 4)
        cy = table_top + int(height * 0.15) + rng.randint(-3, 3) + (k % 2) * int(height * 0.08)
        rect = (cx - cw // 2, cy - ch // 2, cx + cw // 2, cy + ch // 2)
        draw.rounded_rectangle(rect, radius=max(2, cw // 10), fill=colour, outline=(60, 40, 30),
                               width=max(1, width // 640))
        boxes.append((label, rect))
    ex, ey = _effector_px(camera, t)
    base = (int(width * 0.95), int(height * 0.05))
    elbow = (int((base[0] + ex) / 2 + width * 0.05), int(min(base[1], ey) + height * 0.02))
    arm_w = max(3, width // 60)
    draw.line([base, elbow, (int(ex), int(ey))], fill=(120, 120, 125), width=arm_w)
    r = arm_w
    draw.ellipse((int(ex) - r, int(ey) - r, int(ex) + r, int(ey) + r), fill=(80, 80, 85))
    xs, ys = (base[0], elbow[0], int(ex)), (base[1], elbow[1], int(ey))
    boxes.append(("robot manipulator", (max(0, min(xs) - r), max(0, min(ys) - r),
                                        min(width, max(xs) + r), min(height, max(ys) + r))))
    return img, boxes


def write_demo(out: str, n: int = 12, width: int = 1920, height: int = 1080, seed: int = 7
               ) -> dict[str, str]:
    """Write the sample dataset; returns the paths of its parts. Deterministic for a seed.

    ``out`` must be missing or empty (RefusedError otherwise): the demo's labels would replace
    a user's files of the same names.
    """
    if os.path.lexists(out):
        if not os.path.isdir(out):
            raise RefusedError(out, "exists and is not a folder")
        if os.listdir(out):
            raise RefusedError(out, "is not empty; the demo is written only into a new or "
                                    "empty folder")
    # Built in a hidden sibling and renamed into place: a full disk or a kill leaves no
    # half-written OUT that the next run would refuse as not empty.
    out = os.path.abspath(out)
    make_dirs(os.path.dirname(out))
    sweep_stale_partials(out)
    try:
        work = tempfile.mkdtemp(prefix=partial_prefix(out), dir=os.path.dirname(out))
        os.chmod(work, new_dir_mode())
    except OSError as exc:
        raise AnnotationFileError(out, f"cannot write the demo: {exc.strerror or exc}") from exc
    try:
        _write_demo(work, out, n, width, height, seed)
        empty = replace_folder(work, out)
        if empty is not None:
            os.rmdir(empty)
    except (OSError, AnnotationFileError) as exc:
        shutil.rmtree(work, ignore_errors=True)
        what = exc.reason if isinstance(exc, AnnotationFileError) else (exc.strerror or exc)
        where = exc.path if isinstance(exc, AnnotationFileError) else exc.filename
        where = os.path.relpath(where, work) if where and str(where).startswith(work) else None
        raise AnnotationFileError(out, f"cannot write the demo: {what}"
                                       + (f" (at {where})" if where else "")
                                       + "; nothing written: free some space or choose "
                                         "another folder") from exc
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    return {k: os.path.join(out, k) for k in ("images", "labels", "truth")} | {
        "poses": os.path.join(out, "poses.csv"), "camera": os.path.join(out, "camera.json")}


def _write_demo(work: str, out: str, n: int, width: int, height: int, seed: int) -> None:
    """The demo's files under ``work``; the annotations name their images under ``out``."""
    rng = random.Random(seed)
    camera = demo_camera(width, height)
    paths = {k: os.path.join(work, k) for k in ("images", "labels", "truth")}
    for p in paths.values():
        make_dirs(p)
    for i in range(n):
        stamp = START_NS + i * FRAME_PERIOD_NS + rng.randint(0, 4) * 1_000_000
        name = f"{stamp}.jpg"
        img, drawn = _draw_frame(rng, stamp / 1e9 - START_NS / 1e9, width, height, camera)
        jpeg = io.BytesIO()  # Pillow's own file writes ignored a full disk (a cut JPEG)
        img.save(jpeg, "JPEG", quality=88)
        atomic_write_bytes(os.path.join(paths["images"], name), jpeg.getvalue())
        truth = ImageAnnotation(filename=name, width=width, height=height, folder="images",
                                path=os.path.join(out, "images", name))
        for label, rect in drawn:
            truth.add_box(label, rect)
        t = stamp / 1e9 - START_NS / 1e9
        ex, ey = _effector_px(camera, t)
        points = centres(list(truth.boxes.values()))
        points[-1] = (ex, ey)  # the robot, drawn last
        mat = point_predicate_matrix(points)
        ids = list(truth.boxes)
        for a, s in enumerate(ids):
            for b, o in enumerate(ids):
                if a != b and mat[a, b]:
                    truth.add_relation(s, mat[a, b], o)
        truth.robot_position = RobotPosition(*_effector_xyz(t), frame="base_link")
        stem = str(stamp)
        write_voc(truth, os.path.join(paths["truth"], stem + ".xml"))
        if i % 4 == 0:
            write_reference([truth], os.path.join(paths["labels"], stem + ".json"))
        elif i % 4 in (1, 2):
            labelled = truth.copy()
            labelled.robot_position = None
            if i % 4 == 2:
                for rid in list(labelled.relations):
                    labelled.remove_relation(rid)
            if i == MISLABELLED_FRAME:
                rel = next(iter(labelled.relations.values()))
                labelled.set_predicate(rel.id, DEFAULT_INVERSES[rel.predicate])
            write_voc(labelled, os.path.join(paths["labels"], stem + ".xml"))
    _write_poses(os.path.join(work, "poses.csv"), n)
    save_camera(camera, os.path.join(work, "camera.json"))


def _write_poses(path: str, n: int) -> None:
    fields = ["%time", "field.header.seq", "field.header.stamp", "field.header.frame_id",
              "field.pose.position.x", "field.pose.position.y", "field.pose.position.z",
              "field.pose.orientation.x", "field.pose.orientation.y", "field.pose.orientation.z",
              "field.pose.orientation.w"]
    rows = [",".join(fields)]
    end = START_NS + n * FRAME_PERIOD_NS
    stamp, seq = START_NS - 100_000_000, 0
    while stamp <= end:
        x, y, z = _effector_xyz(stamp / 1e9 - START_NS / 1e9)
        rows.append(f"{stamp + 1_500_000},{seq},{stamp},base_link,{x},{y},{z},0.0,0.0,0.0,1.0")
        stamp += POSE_PERIOD_NS
        seq += 1
    atomic_write_text(path, "\n".join(rows) + "\n")
