"""`labelimg-rel propagate` and `suggest --write` run in another process on the folder while the
window steps through it: the file list follows their files within a second, every frame shows
what its file holds, the window never writes over them, and unsaved edits on a frame they
rewrote are kept until the save asks."""

from __future__ import annotations

import subprocess
import sys

from gui_helpers import Answers, draw_box, key
from PyQt5.QtCore import Qt
from test_file_list_follows_outside_writers import FOLLOW_MS, SIZE

from labelimg_rel.dataset import Status
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.history import versions

FRAMES = [f"frame_{i:04d}.png" for i in range(1, 9)]


def frames(tmp_path, labelled: list[int], relations: int):
    """Eight frames; those in ``labelled`` (1-based) get 3 boxes and ``relations``."""
    from conftest import make_image
    from outside_writer import annotation

    folder = tmp_path / "frames"
    for name in FRAMES:
        make_image(folder / name, SIZE)
    for i in labelled:
        name = FRAMES[i - 1]
        write_voc(annotation(name, *SIZE, 3, relations), folder / name.replace(".png", ".xml"))
    return folder


def command(*args: object) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "labelimg_rel", *map(str, args)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def step_while(window, qtbot, proc: subprocess.Popen) -> int:
    """D to the last frame and A back to the first, again and again, until ``proc`` ends."""
    steps, direction = 0, 1
    while proc.poll() is None or steps < 4:
        before = window.current
        key(window, Qt.Key_D if direction > 0 else Qt.Key_A)
        if window.current == before:
            direction = -direction
        steps += 1
        qtbot.wait(15)
    return steps


def file_of(folder, name: str):
    return folder / name.replace(".png", ".xml")


def every_frame_shows_its_file(window, folder) -> None:
    for name in FRAMES:
        window.open_image(name)
        on_disk = read_voc(file_of(folder, name))
        ann = window.doc.ann
        assert (len(ann.boxes), len(ann.relations)) == (len(on_disk.boxes),
                                                        len(on_disk.relations)), name
        assert not window.carry.pending and not window.doc.is_dirty()


def test_propagate_beside_the_window(make_window, tmp_path, qtbot):
    folder = frames(tmp_path, [1], 6)
    window = make_window(folder, autosave=True)
    proc = command("propagate", folder)
    step_while(window, qtbot, proc)
    assert proc.wait(timeout=120) == 0, proc.stderr.read()
    model = window.files_panel.model
    qtbot.waitUntil(lambda: all(model.infos[n].status == Status.ANNOTATED
                                and model.infos[n].propagated for n in FRAMES[1:]),
                    timeout=FOLLOW_MS)
    for name in FRAMES[1:]:  # each file is propagate's, not replaced by the window
        kept = versions(str(file_of(folder, name)))
        assert [v.writer for v in kept] == ["propagate"], name
        assert "<propagated_from" in file_of(folder, name).read_text(encoding="utf-8")
    every_frame_shows_its_file(window, folder)


def test_suggest_write_beside_the_window(make_window, tmp_path, qtbot):
    folder = frames(tmp_path, list(range(1, 9)), 0)
    window = make_window(folder, autosave=True)
    proc = command("suggest", folder, "--write")
    step_while(window, qtbot, proc)
    assert proc.wait(timeout=120) == 0, proc.stderr.read()
    model = window.files_panel.model
    qtbot.waitUntil(lambda: all(model.infos[n].relations == 6 for n in FRAMES),
                    timeout=FOLLOW_MS)
    for name in FRAMES:
        assert [v.writer for v in versions(str(file_of(folder, name)))][0] == "suggest"
    every_frame_shows_its_file(window, folder)


def test_unsaved_edits_on_a_frame_suggest_rewrote_ask_before_saving(make_window, tmp_path,
                                                                     qtbot):
    folder = frames(tmp_path, list(range(1, 9)), 0)
    window = make_window(folder, autosave=True)
    draw_box(window, "yel", (200, 150), (300, 220))
    assert window.doc.is_dirty()
    proc = command("suggest", folder, "--write")
    assert proc.wait(timeout=120) == 0, proc.stderr.read()
    target = file_of(folder, FRAMES[0])
    qtbot.waitUntil(lambda: "edits are kept" in window.statusBar().currentMessage(),
                    timeout=FOLLOW_MS)
    assert len(window.doc.ann.boxes) == 4 and window.doc.ann.relations == {}  # mine
    theirs = target.read_bytes()
    answers = Answers("cancel")
    key(window, Qt.Key_D)  # autosave on leaving asks
    assert answers.done and answers.seen[0][0] == "File changed on disk"
    assert window.current == FRAMES[0] and target.read_bytes() == theirs
    answers = Answers("load_theirs")
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert answers.done and len(window.doc.ann.relations) == 6
