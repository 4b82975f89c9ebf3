"""Closing the window stops a Dataset Statistics read in flight (nothing arrives after the
window is gone), while the window's other events never pass through the dialog: it listens
to the window's native window being hidden, with no event filter on the window (through one,
PyQt once failed to wrap a QChildEvent). A window that stays open (minimised, or its close
cancelled) keeps reading."""

from __future__ import annotations

import time

from conftest import make_image
from PyQt5.QtCore import QEvent
from PyQt5.QtWidgets import QLabel

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.gui.panels import stats_dialog
from labelimg_rel.gui.panels.stats_dialog import StatsDialog
from labelimg_rel.model import ImageAnnotation


def folder_of(tmp_path, n: int):
    folder = tmp_path / "images"
    for i in range(n):
        name = f"{i:04d}.png"
        make_image(folder / name, (64, 48))
        ann = ImageAnnotation(filename=name, width=64, height=48)
        ann.add_box("cup", (1, 1, 20, 20))
        write_voc(ann, str(folder / f"{i:04d}.xml"))
    return folder


def test_closing_the_window_stops_a_stats_read_without_filtering_its_events(
        make_window, tmp_path, qtbot, monkeypatch):
    seen: list = []  # what reaches a StatsDialog's eventFilter: nothing should
    real = StatsDialog.eventFilter
    monkeypatch.setattr(StatsDialog, "eventFilter",
                        lambda self, obj, event: seen.append(event.type()) or
                        real(self, obj, event))
    held = stats_dialog._Reader.load

    def slow(self, *a, **kw):  # a read that lasts until it is stopped or let go
        while not self._stop.is_set() and not released:
            time.sleep(0.005)
        return held(self, *a, **kw)

    released = False
    monkeypatch.setattr(stats_dialog._Reader, "load", slow)
    window = make_window(folder_of(tmp_path, 20))
    window.acts.stats.trigger()
    dlg = window.stats_dialog
    thread = dlg.reading
    assert thread is not None
    QLabel("a new child", window).show()  # the window gets ChildAdded, Polish...
    window.showMinimized()  # still open: the read goes on
    qtbot.wait(50)
    assert dlg.reading is thread
    assert QEvent.Type.ChildAdded not in seen and not seen
    window.showNormal()
    released = True
    qtbot.waitUntil(lambda: dlg.reading is None and dlg.stats is not None, timeout=20000)

    released = False
    dlg.refresh()  # a read in flight again
    thread, first = dlg.reading, dlg.stats
    assert thread is not None
    window.close()
    assert dlg.reading is None and thread.isFinished()  # stopped and waited for
    qtbot.wait(100)
    assert dlg.stats is first  # nothing arrived after the window was gone
