"""Preferences in QSettings (INI format, user scope): tests point QSettings.setPath elsewhere.

What belongs to a dataset (its save dir, pose file, export folder, save format) is kept per image
folder, in a group keyed by a hash of the folder's absolute path, never as loose last-used values:
a loose "last save dir" once paired one folder's images with another folder's annotations.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass

from PyQt5.QtCore import QByteArray, QSettings

from ..format_names import canonical_format

ORGANIZATION, APPLICATION = "LabelImg-Rel", "labelimg-rel"


@dataclass
class FolderRecord:
    """What was last used with one image folder ("" = nothing remembered)."""

    image_dir: str
    save_dir: str = ""
    poses: str = ""
    export_dir: str = ""
    save_format: str = ""  # "voc", "reference", "yolo"; "" = never chosen (VOC)
    pose_topic: str = ""  # within a ROS bag: the topic and tf child frame picked for it
    pose_frame: str = ""
    pose_reference: str = ""  # the frame a tf frame's position is given in ("" = the root)
    last_image: str = ""  # the image open when the folder was left: a relaunch reopens it


FOLDER_KEYS = ("save_dir", "poses", "export_dir", "save_format", "pose_topic", "pose_frame",
               "pose_reference", "last_image")


def folder_group(image_dir: str) -> str:
    """The settings group of an image folder: a hash of its absolute path (INI-key safe)."""
    path = os.path.normcase(os.path.abspath(image_dir))
    return "folders/" + hashlib.sha1(path.encode("utf-8", "surrogateescape")).hexdigest()[:20]


class Preferences:
    def __init__(self) -> None:
        self.qs = QSettings(QSettings.Format.IniFormat, QSettings.Scope.UserScope, ORGANIZATION,
                            APPLICATION)

    def _bool(self, key: str, default: bool) -> bool:
        value = self.qs.value(key, default)
        return value if isinstance(value, bool) else str(value).lower() in ("true", "1", "yes")

    @property
    def autosave(self) -> bool:
        return self._bool("autosave", True)

    @autosave.setter
    def autosave(self, value: bool) -> None:
        self.qs.setValue("autosave", bool(value))

    def flag(self, key: str, default: bool) -> bool:
        return self._bool(key, default)

    def set_flag(self, key: str, value: bool) -> None:
        self.qs.setValue(key, bool(value))

    def text(self, key: str) -> str:
        return str(self.qs.value(key, "") or "")

    def set_text(self, key: str, value: str) -> None:
        self.qs.setValue(key, value)

    def folder(self, image_dir: str) -> FolderRecord:
        """The record of ``image_dir`` (empty when the folder was never opened)."""
        group = folder_group(image_dir)
        values = {k: str(self.qs.value(f"{group}/{k}", "") or "") for k in FOLDER_KEYS}
        values["save_format"] = canonical_format(values["save_format"])  # an older spelling
        return FolderRecord(os.path.abspath(image_dir), **values)

    def remember_folder(self, image_dir: str, **values: str) -> None:
        """Update some of the FOLDER_KEYS values for ``image_dir``."""
        group = folder_group(image_dir)
        self.qs.setValue(f"{group}/image_dir", os.path.abspath(image_dir))
        for key, value in values.items():
            if key not in FOLDER_KEYS:
                raise KeyError(key)
            self.qs.setValue(f"{group}/{key}", value)

    def geometry(self) -> QByteArray | None:
        value = self.qs.value("window/geometry")
        return value if isinstance(value, QByteArray) else None

    def save_window(self, geometry: QByteArray, state: QByteArray) -> None:
        self.qs.setValue("window/geometry", geometry)
        self.qs.setValue("window/state", state)

    def window_state(self) -> QByteArray | None:
        value = self.qs.value("window/state")
        return value if isinstance(value, QByteArray) else None

    def sync(self) -> None:
        self.qs.sync()
