"""Where robot poses come from: a text export (CSV, TUM, EuRoC…) or a ROS bag, told apart here
so every command, the window and the export take either with the same options."""

from __future__ import annotations

import os
import stat
from collections.abc import Callable

from ..errors import AnnotationFileError
from ..pose_track import PoseTrack
from .poses import load_poses

BAG_SUFFIXES = (".bag", ".db3", ".mcap")
ROS1_MAGIC = b"#ROSBAG V2.0\n"


def is_bag(path: str | os.PathLike[str]) -> bool:
    """A ROS 1 bag, a ROS 2 recording folder, or a single ROS 2 .db3/.mcap file."""
    from .rosbag_io import is_ros2_metadata

    path = os.fspath(path)
    if os.path.isdir(path) or is_ros2_metadata(path):
        return True  # a ROS 2 recording is a folder; anything else is refused by the reader
    if path.lower().endswith(BAG_SUFFIXES):
        return True
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return False  # a FIFO would block the peek; the pose reader refuses it
        with open(path, "rb") as fh:
            return fh.read(len(ROS1_MAGIC)) == ROS1_MAGIC
    except OSError:
        return False


def load_pose_source(path: str | os.PathLike[str], stamp: str = "header",
                     topic: str | None = None, frame: str | None = None,
                     relative_to: str | None = None,
                     progress: Callable[[int, int], bool] | None = None) -> PoseTrack:
    """The pose track of a text pose file or of one bag topic (``topic``/``frame`` pick it)."""
    path = os.fspath(path)
    if os.path.basename(path) == "metadata.yaml":  # a ROS 2 recording picked by its metadata
        path = os.path.dirname(path) or "."
    if not os.path.exists(path):
        raise AnnotationFileError(path, "no such pose file or bag")
    if is_bag(path):
        from .rosbag import load_bag_poses

        return load_bag_poses(path, topic, frame, relative_to, stamp, progress)
    if topic is not None or frame is not None or relative_to is not None:
        raise AnnotationFileError(path, "--topic, --frame and --relative-to apply to ROS bags; "
                                        "this is a text pose file")
    return load_poses(path, stamp)
