"""Start the application: QApplication, preferences, the demo dataset, the main window.

This is the one gui module that imports the window: it builds it, then asks it to open what
the command line named (the window's own methods; no component is reached into).
"""

from __future__ import annotations

import os
import sys

from PyQt5.QtCore import QStandardPaths
from PyQt5.QtWidgets import QApplication

from ..errors import AnnotationFileError
from ..paths import load_label_set
from .main_window import MainWindow
from .settings import APPLICATION, ORGANIZATION, Preferences


def no_display() -> str | None:
    """Why the window cannot open here, said before Qt aborts the process with a page of
    plugin names; None where a display (or a chosen Qt platform) is there."""
    if not sys.platform.startswith("linux") or os.environ.get("QT_QPA_PLATFORM"):
        return None
    if os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return None
    return ("no display to open the window on (DISPLAY is not set): run it in a desktop "
            "session, under `xvfb-run`, or with QT_QPA_PLATFORM=offscreen; the subcommands "
            "need no display")


def demo_dir() -> str:
    base = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return os.path.join(base or os.path.expanduser("~/.labelimg-rel"), "demo")


def demo_note() -> str:
    return f"Demo dataset in {os.path.abspath(demo_dir())}"


def ensure_demo() -> dict[str, str]:
    """Build the demo dataset once in the user data folder; reuse it afterwards."""
    from ..demo import write_demo

    out = demo_dir()
    paths = {k: os.path.join(out, k) for k in ("images", "labels", "truth")}
    paths["poses"] = os.path.join(out, "poses.csv")
    if not os.path.isfile(paths["poses"]):
        paths = write_demo(out)
    return paths


START_HINT = ("Open a folder of images: File → Open Dir… (Ctrl+U); labelimg-rel --demo opens "
              "a sample; F1 lists the keys")


def create_window(image_dir: str | None = None, classes_file: str | None = None,
                  predicates_file: str | None = None, save_dir: str | None = None,
                  demo: bool = False, poses_file: str | None = None,
                  pose_pick: dict[str, str] | None = None,
                  predictions: str | None = None, show: bool = False) -> MainWindow:
    """The window on ``image_dir`` (default: the folder open at the last exit). A folder opened
    without ``save_dir``/``poses_file`` gets the ones last used with THAT folder (its record in
    the settings), never another folder's. ``show``: the window is on screen before the folder
    opens, so a question it asks (which bag topic?) comes up over it, not over a blank screen."""
    labels = load_label_set(classes_file, predicates_file)
    prefs = Preferences()
    window = MainWindow(labels, prefs)
    if show:
        window.show()
        QApplication.processEvents()
    if demo:
        paths = ensure_demo()
        image_dir, save_dir = paths["images"], save_dir or paths["labels"]
        poses_file = poses_file or paths["poses"]
    elif image_dir is None and os.path.isdir(prefs.text("last_dir")):
        image_dir = prefs.text("last_dir")
    if image_dir:
        window.open_dir(image_dir, save_dir, poses_file, pose_pick)
    elif poses_file:
        window.load_poses(poses_file, pose_pick)
    if predictions:
        window.predictions.load(predictions)
    if demo:
        window.status.message(demo_note(), 15000)
    elif window.dataset is None and not window.status.current():
        window.status.message(START_HINT)  # a blank canvas said nothing of where to begin
    return window


def run_app(image_dir: str | None = None, classes_file: str | None = None,
            predicates_file: str | None = None, save_dir: str | None = None,
            poses_file: str | None = None, demo: bool = False,
            pose_pick: dict[str, str] | None = None, predictions: str | None = None) -> int:
    missing = no_display()
    if missing and QApplication.instance() is None:
        print(f"labelimg-rel: {missing}", file=sys.stderr)
        return 2
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName(ORGANIZATION)
    app.setApplicationName(APPLICATION)
    try:
        window = create_window(image_dir, classes_file, predicates_file, save_dir, demo,
                               poses_file, pose_pick, predictions, show=True)
    except (OSError, AnnotationFileError) as exc:
        print(f"labelimg-rel: {exc}", file=sys.stderr)
        return 2
    if demo:
        print(f"labelimg-rel: {demo_note()}")  # where its images and labels are
    window.show()
    return app.exec_()
