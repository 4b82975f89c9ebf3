"""The folder watch is debounced but never postponed: a writer that rewrites a label file every
millisecond is still reported while it writes, not only once it stops."""

from __future__ import annotations

import os
import threading
import time

from labelimg_rel.gui.folder_watch import FolderWatch


def test_a_file_rewritten_every_millisecond_is_reported_while_it_is_written(tmp_path, qtbot):
    watch = FolderWatch(poll_ms=60_000)  # directory events only: the poll must not help
    watch.watch([str(tmp_path)])
    assert watch.watching
    seen: list[float] = []
    watch.changed.connect(lambda stems: seen.append(time.monotonic()) if "a" in stems else None)
    stop = threading.Event()

    def writer() -> None:
        k = 0
        while not stop.is_set():
            k += 1
            tmp = tmp_path / ".a.xml.tmp"
            tmp.write_text(f"<annotation>{k}</annotation>")
            os.replace(tmp, tmp_path / "a.xml")
            time.sleep(0.001)

    thread = threading.Thread(target=writer)
    start = time.monotonic()
    thread.start()
    try:
        qtbot.waitUntil(lambda: len(seen) >= 2, timeout=3000)
    finally:
        stop.set()
        thread.join()
        watch.stop()
    assert seen[0] - start < 1.0  # reported during the burst, not after it


def test_a_deleted_file_and_a_new_one_are_both_reported(tmp_path, qtbot):
    (tmp_path / "a.xml").write_text("x")
    watch = FolderWatch()
    watch.watch([str(tmp_path)])
    with qtbot.waitSignal(watch.changed, timeout=2000) as blocker:
        os.unlink(tmp_path / "a.xml")
        (tmp_path / "b.json").write_text("[]")
        (tmp_path / "c.png").write_text("not a label file")
    stems = set(blocker.args[0])
    if stems != {"a", "b"}:  # the two may come in two checks
        with qtbot.waitSignal(watch.changed, timeout=2000) as more:
            pass
        stems |= set(more.args[0])
    assert stems == {"a", "b"}
    watch.stop()
