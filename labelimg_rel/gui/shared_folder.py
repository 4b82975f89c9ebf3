"""A folder other writers share: the window follows the disk (``disk_follow``), offers the
repairs of stripped or repeated relations (``file_repairs``) and the file's kept versions
(``versions``). Installed together, as ``w.disk``, ``w.repairs`` and ``w.versions``."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .disk_follow import DiskFollow
from .file_repairs import FileRepairs
from .versions import install as install_versions

if TYPE_CHECKING:
    from .main_window import MainWindow


def install(w: MainWindow) -> None:
    w.disk = DiskFollow(w)
    w.repairs = FileRepairs(w)
    w.versions = install_versions(w)
