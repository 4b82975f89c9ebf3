"""Shared fixtures. Qt runs offscreen so plain `python -m pytest` works without a display."""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
# tests/unit and tests/e2e import the shared helpers (gui_helpers, fuzz_corpus) by bare name.
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import pytest
from PIL import Image

from labelimg_rel.model import ImageAnnotation


def make_image(path, size=(640, 480), colour=(90, 120, 150)) -> str:
    os.makedirs(os.path.dirname(str(path)), exist_ok=True)
    Image.new("RGB", size, colour).save(str(path))
    return str(path)


STUCK_DIALOG_S = 30.0  # longer than any test waits to answer a question it expects


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Tests under tests/e2e/ drive a real window; tests/unit/ never build one: mark each half so
    either runs alone (``-m unit`` / ``-m e2e``)."""
    for item in items:
        parts = item.path.parts
        if "e2e" in parts:
            item.add_marker(pytest.mark.e2e)
        elif "unit" in parts:
            item.add_marker(pytest.mark.unit)


@pytest.fixture
def two_cups() -> ImageAnnotation:
    """Two boxes with the same label: the case the reference tool got wrong."""
    ann = ImageAnnotation(filename="a.jpg", width=640, height=480)
    ann.add_box("cup", (10, 10, 100, 100))
    ann.add_box("cup", (300, 10, 400, 100))
    ann.add_box("robot manipulator", (150, 200, 250, 400))
    ann.add_relation(1, "left of", 2)
    ann.add_relation(3, "below", 2)
    return ann


@pytest.fixture
def isolated_settings(tmp_path, monkeypatch):
    """QSettings go to a private folder so tests never read or write the user's preferences."""
    from PyQt5.QtCore import QSettings

    folder = tmp_path / "settings"
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, str(folder))
    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path / "xdg-data"))
    return folder


@pytest.fixture
def demo_data(tmp_path):
    """A small demo dataset on disk (6 frames at 480x270)."""
    from labelimg_rel.demo import write_demo

    return write_demo(str(tmp_path / "demo"), n=6, width=480, height=270)


@pytest.fixture
def make_window(qtbot, isolated_settings):
    """Build a real main window on a folder; the window is shown offscreen.

    Teardown closes every window with any question it asks answered Cancel (a failed test must
    not leave a modal dialog blocking the run, nor have teardown write through one), then shuts
    its image loader down (workers awaited with the GIL released) before Qt destroys it:
    destroying a busy thread pool can deadlock."""
    from PyQt5 import sip
    from PyQt5.QtCore import QTimer
    from PyQt5.QtWidgets import QApplication

    from labelimg_rel.gui.main_window import MainWindow
    from labelimg_rel.paths import load_label_set

    windows = []
    stuck: list[str] = []
    seen: dict[int, float] = {}  # id of the modal dialog on screen -> when it was first seen

    def watchdog() -> None:
        """A question nobody answers would hang the run: pytest-timeout's signal cannot
        interrupt Qt's modal loop. After STUCK_DIALOG_S the dialog is cancelled and the test
        fails at teardown."""
        dialog = QApplication.activeModalWidget()
        if dialog is None:
            seen.clear()
            return
        first = seen.setdefault(id(dialog), time.monotonic())
        if time.monotonic() - first > STUCK_DIALOG_S:
            stuck.append(f"{type(dialog).__name__} {dialog.windowTitle()!r}")
            seen.pop(id(dialog))
            dialog.reject()

    dog = QTimer()
    dog.timeout.connect(watchdog)
    dog.start(500)

    def cancel_dialog() -> None:
        dialog = QApplication.activeModalWidget()
        if dialog is not None:
            dialog.reject()

    def close_quietly(window) -> None:
        """Run by pytest-qt before it closes the window (which comes before fixture teardown):
        every question answered Cancel, the edits dropped, the loader's workers awaited."""
        if sip.isdeleted(window) or getattr(window, "_closed_by_fixture", False):
            return
        window._closed_by_fixture = True
        guard = QTimer()
        guard.timeout.connect(cancel_dialog)
        guard.start(50)
        try:
            window.close()
            if window.isVisible():  # the question was cancelled: drop the edits, close
                window.doc.mark_saved()
                window.close()
            window.loader.shutdown()
        finally:
            guard.stop()

    def build(image_dir=None, save_dir=None, autosave=None):
        window = MainWindow(load_label_set())
        windows.append(window)
        if autosave is not None:
            window.acts.autosave.setChecked(autosave)
        qtbot.addWidget(window, before_close_func=close_quietly)
        window.resize(1200, 800)
        window.show()
        window.activateWindow()
        qtbot.waitUntil(lambda: QApplication.activeWindow() is window)
        if image_dir is not None:
            window.open_dir(str(image_dir), str(save_dir) if save_dir else None)
            window.files_panel.model.finish_scan()
            window.view.fit_window()
        return window

    yield build
    try:
        for window in windows:
            close_quietly(window)
    finally:
        dog.stop()
    if stuck:
        pytest.fail(f"a dialog waited {STUCK_DIALOG_S:.0f} s for an answer and was cancelled: "
                    + "; ".join(stuck))


@pytest.fixture
def loader():
    """A bare image loader, shut down before it is destroyed (a busy pool's destructor
    deadlocks)."""
    from labelimg_rel.gui.image_loader import ImageLoader

    made = []

    def build(**kwargs):
        made.append(ImageLoader(**kwargs))
        return made[-1]

    yield build
    for each in made:
        assert each.shutdown()
