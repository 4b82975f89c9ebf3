"""A held D: the auto-repeats the window system queued while a switch was busy make one switch
between them, not one each (each used to open its image in full before any frame was painted,
and the canvas fell seconds behind the key). A press that is not a repeat, queued behind them,
acts on the image the repeats lead to."""

from conftest import make_image
from gui_helpers import key
from PyQt5.QtCore import QEvent, Qt
from PyQt5.QtGui import QKeyEvent
from PyQt5.QtWidgets import QApplication

from labelimg_rel.formats.voc import write_voc
from labelimg_rel.model import ImageAnnotation


def frames(folder, n: int) -> None:
    for i in range(n):
        name = f"frame_{i:02d}.png"
        make_image(folder / name, (480, 320), (60 + 15 * i, 110, 140))
        ann = ImageAnnotation(filename=name, width=480, height=320)
        a = ann.add_box("red container", (40 + i, 200, 140, 280))
        b = ann.add_box("orange container", (200, 210, 300, 290))
        ann.add_relation(a.id, "left of", b.id)
        write_voc(ann, folder / f"frame_{i:02d}.xml")


def queue_key(window, k, repeat: bool, text: str = "") -> None:
    """A key press waiting in the queue, as the window system delivers a held key's repeats."""
    QApplication.postEvent(window.view, QKeyEvent(QEvent.KeyPress, k, Qt.NoModifier, text,
                                                  repeat))


def test_a_held_key_keeps_at_most_one_switch_pending(make_window, tmp_path, qtbot):
    frames(tmp_path / "img", 12)
    window = make_window(tmp_path / "img")
    images = window.dataset.images
    window.loader.settle()
    qtbot.wait(100)
    opened: list[str] = []
    window.doc.reset.connect(lambda: opened.append(window.current))
    key(window, Qt.Key_D)  # the press: at once, as ever
    assert window.current == images[1] and opened == [images[1]]
    for _ in range(4):  # its repeats, queued while the switch ran
        queue_key(window, Qt.Key_D, True, "d")
    qtbot.waitUntil(lambda: window.current == images[5])
    qtbot.wait(50)  # nothing more to come
    assert len(opened) <= 3, opened  # the press, at most one before a paint, one for the rest
    assert sorted(window.scene.arrows) == sorted(window.doc.ann.relations)
    qtbot.wait(300)
    assert window.relations_panel.model.ids == list(window.doc.ann.relations)  # docks follow


def test_a_press_queued_behind_held_repeats_acts_on_the_image_they_lead_to(
        make_window, tmp_path, qtbot):
    frames(tmp_path / "img", 12)
    window = make_window(tmp_path / "img")
    images = window.dataset.images
    window.loader.settle()
    qtbot.wait(100)
    key(window, Qt.Key_D)
    for _ in range(3):
        queue_key(window, Qt.Key_D, True, "d")
    queue_key(window, Qt.Key_Space, False, " ")  # Space: verify the image shown
    qtbot.waitUntil(lambda: window.doc.ann.verified)
    assert window.current == images[4]
    window.doc.mark_saved()


def test_a_held_key_shows_the_frame_it_waits_for_before_moving_on(make_window, tmp_path,
                                                                   qtbot, monkeypatch):
    # A decode slower than the key's period was cancelled by every next repeat, and no frame
    # showed until the key was let go; now the repeats wait for the frame being decoded.
    from labelimg_rel.gui.canvas import view as view_module

    monkeypatch.setattr(view_module, "HOLD_MS", 20_000)  # however slow the decode is here
    frames(tmp_path / "img", 8)
    window = make_window(tmp_path / "img")
    images = window.dataset.images
    window.loader.settle()
    window.loader.clear()  # nothing decoded: each frame waits for its pixels
    qtbot.wait(100)
    shown: list[str] = []
    window.image_shown.connect(shown.append)
    key(window, Qt.Key_D)
    assert window.view.frame_held()
    for _ in range(3):
        queue_key(window, Qt.Key_D, True, "d")
    qtbot.waitUntil(lambda: shown[-1:] == [images[4]], timeout=20_000)
    assert shown == [images[1], images[4]]
