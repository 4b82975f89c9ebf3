"""A folder other writers share: the window follows the disk (``disk_follow``), offers the
repairs of stripped or repeated relations (``file_repairs``) and the file's kept versions
(``versions``). Built together, as they share what they watch: the open image's files."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from PyQt5.QtWidgets import QWidget

from ..model import LabelSet
from .disk_follow import DiskFollow
from .document import AnnotationDocument
from .file_repairs import FileRepairs
from .panels.files_panel import FileListModel
from .panels.issues_panel import IssuesPanel
from .reporting import Reporter
from .services import OpenFolder
from .versions import FileVersions


@dataclass
class SharedFolder:
    disk: DiskFollow
    repairs: FileRepairs
    versions: FileVersions


def build_shared_folder(parent: QWidget, doc: AnnotationDocument, folder: OpenFolder,
                        files: FileListModel, issues: IssuesPanel, labels: LabelSet,
                        status: Reporter, reload_image: Callable[[], None],
                        busy: Callable[[], bool]) -> SharedFolder:
    """The three; ``reload_image`` and ``busy`` as DiskFollow takes them. A reload the disk
    follower reports names what the repairs found the new file lost."""
    repairs: list[FileRepairs] = []  # built second: each reacts to an opened image in turn
    disk = DiskFollow(parent, doc, folder, files, labels, status, reload_image, busy,
                      lambda: repairs[0].lost_message())
    repairs.append(FileRepairs(parent, doc, folder, issues, status))
    return SharedFolder(disk, repairs[0], FileVersions(parent, doc, folder, status))
