"""The folder watch's periodic re-stat compares the folder's snapshots in its scan thread: on a
20,000-image folder that comparison held the GUI thread for tens of milliseconds every 0.7 s
(a held D stalled on it). What it reports is the same."""

from __future__ import annotations

import threading

from labelimg_rel.gui import folder_watch
from labelimg_rel.gui.folder_watch import FolderWatch


def test_the_periodic_check_compares_snapshots_off_the_gui_thread(tmp_path, qtbot, monkeypatch):
    for k in range(300):
        (tmp_path / f"f{k:04d}.jpg").write_bytes(b"")
        (tmp_path / f"f{k:04d}.xml").write_text("<annotation/>")
    watch = FolderWatch(poll_ms=60_000)
    watch.watch([str(tmp_path)])
    threads: list[threading.Thread] = []
    original = folder_watch._changed_paths

    def recording(before, now):
        threads.append(threading.current_thread())
        return original(before, now)

    monkeypatch.setattr(folder_watch, "_changed_paths", recording)
    seen: list[set[str]] = []
    watch.changed.connect(seen.append)
    (tmp_path / "f0007.xml").write_text("<annotation><object/></annotation>")
    (tmp_path / "f0009.xml").unlink()
    watch.check()
    qtbot.waitUntil(lambda: bool(seen), timeout=5000)
    watch.stop()
    assert seen == [{"f0007", "f0009"}]
    assert threads and all(t is not threading.main_thread() for t in threads)
