"""After a frame is shown, its neighbours' annotation files are read and parsed off the GUI
thread; a D onto one takes that parse only while the file still holds the same bytes, so an
outside writer's change is always what opens."""

import os
import threading

from gui_helpers import key
from PIL import Image
from PyQt5.QtCore import Qt

from labelimg_rel import dataset_listing
from labelimg_rel.formats.voc import to_voc_bytes
from labelimg_rel.model import ImageAnnotation


def voc(path: str, name: str, label: str) -> None:
    ann = ImageAnnotation(filename=name, width=320, height=240)
    a = ann.add_box(label, (10, 10, 100, 100))
    b = ann.add_box("robot manipulator", (150, 20, 300, 200))
    ann.add_relation(a.id, "left of", b.id)
    with open(path, "wb") as fh:
        fh.write(to_voc_bytes(ann))


def folder(tmp_path) -> tuple[str, str]:
    images, labels = tmp_path / "images", tmp_path / "labels"
    images.mkdir()
    labels.mkdir()
    for i in range(4):
        Image.new("RGB", (320, 240), (40 * i, 90, 120)).save(images / f"{i}.png")
        voc(str(labels / f"{i}.xml"), f"{i}.png", "red container")
    return str(images), str(labels)


def parses(monkeypatch) -> tuple[list[tuple[str, bool]], list[tuple[str, bool]]]:
    """(image name, on the GUI thread) of every parse of an annotation file (the file list's
    scan parses them too, in its own thread), and of every read ahead once it is done."""
    seen: list[tuple[str, bool]] = []
    ahead: list[tuple[str, bool]] = []
    real = dataset_listing.parse_annotation_bytes
    real_ahead = dataset_listing.DatasetFiles.parse_ahead

    def spy(data, path, image_dirs, name, *args, **kwargs):
        seen.append((name, threading.current_thread() is threading.main_thread()))
        return real(data, path, image_dirs, name, *args, **kwargs)

    def spy_ahead(self, name):
        real_ahead(self, name)
        ahead.append((name, threading.current_thread() is threading.main_thread()))

    monkeypatch.setattr(dataset_listing, "parse_annotation_bytes", spy)
    monkeypatch.setattr(dataset_listing.DatasetFiles, "parse_ahead", spy_ahead)
    return seen, ahead


def test_the_neighbours_annotation_is_read_off_the_gui_thread(
        make_window, tmp_path, qtbot, monkeypatch):
    seen, ahead = parses(monkeypatch)
    window = make_window(*folder(tmp_path))
    nxt = window.files_panel.neighbour(window.current, 1)
    qtbot.waitUntil(lambda: (nxt, False) in ahead, timeout=10_000)
    window.loader.settle()
    seen.clear()
    key(window, Qt.Key_D)
    assert window.current == nxt
    assert (nxt, True) not in seen, seen  # the key did not parse it again
    assert [b.label for b in window.doc.ann.boxes.values()] == \
        ["red container", "robot manipulator"]
    assert len(window.doc.ann.relations) == 1


def test_an_outside_write_to_a_prefetched_annotation_is_shown(
        make_window, tmp_path, qtbot, monkeypatch):
    seen, ahead = parses(monkeypatch)
    images, labels = folder(tmp_path)
    window = make_window(images, labels)
    nxt = window.files_panel.neighbour(window.current, 1)
    qtbot.waitUntil(lambda: (nxt, False) in ahead, timeout=10_000)  # parsed ahead ...
    window.loader.settle()
    # ... and then another tool rewrites it.
    voc(os.path.join(labels, os.path.splitext(nxt)[0] + ".xml"), nxt, "blue bowl")
    key(window, Qt.Key_D)
    assert window.current == nxt
    assert sorted(b.label for b in window.doc.ann.boxes.values()) == \
        ["blue bowl", "robot manipulator"]
    assert not window.doc.undo_stack.count()  # opened as on disk, nothing to save
