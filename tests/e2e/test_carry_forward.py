"""Carry-forward in a sequence, driven by keys: D onto an unlabelled frame offers the last
frame's boxes; Space accepts, verifies and steps on (one key per frame), Enter accepts, Esc
discards; the files equal what ``propagate`` writes."""

import os
import shutil

from PyQt5.QtCore import Qt

from labelimg_rel.cli import main
from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.gui_helpers import key

T0, PERIOD, N = 1_650_000_000_000_000_000, 200_000_000, 100
BOXES = (("red container", (10, 60, 40, 85)), ("orange container", (60, 60, 90, 85)),
         ("yellow container", (110, 60, 140, 85)), ("robot manipulator", (50, 5, 120, 40)))


def sequence(tmp_path, n: int = N):
    folder = tmp_path / "seq"
    for i in range(n):
        make_image(folder / f"{T0 + i * PERIOD}.png", (160, 90), (90, 100 + i % 50, 120))
    first = ImageAnnotation(filename=f"{T0}.png", width=160, height=90, verified=True)
    for label, rect in BOXES:
        first.add_box(label, rect)
    write_voc(first, folder / f"{T0}.xml")
    return folder


def xml(folder, i: int):
    return read_voc(folder / f"{T0 + i * PERIOD}.xml")


def test_a_hundred_frames_cost_one_key_each(make_window, tmp_path):
    folder = sequence(tmp_path)
    window = make_window(folder)
    actions = 0
    key(window, Qt.Key_D)  # onto frame 1: its boxes are offered
    actions += 1
    assert window.carry.pending
    for _ in range(1, N):
        key(window, Qt.Key_Space)  # accept + verify + next
        actions += 1
    window.save()
    per_frame = actions / (N - 1)
    assert per_frame <= 1.2, per_frame
    for i in range(1, N):
        ann = xml(folder, i)
        assert [(b.label, b.rect) for b in ann.boxes.values()] == list(BOXES)
        assert len(ann.relations) == 12 and ann.verified


def test_enter_accepts_as_one_undo_step_and_esc_discards(make_window, tmp_path):
    folder = sequence(tmp_path, 4)
    window = make_window(folder)
    key(window, Qt.Key_D)
    key(window, Qt.Key_Return)
    assert len(window.doc.ann.boxes) == 4 and len(window.doc.ann.relations) == 12
    assert not window.doc.ann.verified
    window.doc.undo_stack.undo()
    assert not window.doc.ann.boxes and not window.doc.ann.relations
    window.doc.undo_stack.redo()
    key(window, Qt.Key_D)  # frame 1 autosaves; frame 2 gets frame 1's boxes offered
    assert window.carry.pending
    key(window, Qt.Key_Escape)
    assert not window.carry.pending and not window.doc.ann.boxes
    key(window, Qt.Key_D)
    assert not os.path.exists(folder / f"{T0 + 2 * PERIOD}.xml")  # nothing was written
    assert xml(folder, 1).boxes


def test_the_window_writes_what_propagate_writes(make_window, tmp_path, capsys):
    folder = sequence(tmp_path, 5)
    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    window = make_window(folder)
    key(window, Qt.Key_D)
    for _ in range(4):
        key(window, Qt.Key_Space)
    window.save()
    assert main(["propagate", str(copy)]) == 0
    for i in range(1, 5):
        a, b = xml(folder, i), read_voc(copy / f"{T0 + i * PERIOD}.xml")
        assert [(x.label, x.rect) for x in a.boxes.values()] == \
            [(x.label, x.rect) for x in b.boxes.values()]
        assert {r.key for r in a.relations.values()} == {r.key for r in b.relations.values()}


def test_no_offer_on_a_frame_that_has_labels_or_outside_sequences(make_window, tmp_path):
    folder = tmp_path / "photos"
    for name in ("kitchen.png", "table.png"):
        make_image(folder / name, (160, 90))
    ann = ImageAnnotation(filename="kitchen.png", width=160, height=90)
    ann.add_box("cup", (1, 1, 20, 20))
    write_voc(ann, folder / "kitchen.xml")
    window = make_window(folder)
    key(window, Qt.Key_D)
    assert not window.carry.pending  # names are no frame sequence
    folder2 = sequence(tmp_path, 3)
    other = ImageAnnotation(filename=f"{T0 + PERIOD}.png", width=160, height=90)
    other.add_box("cup", (1, 1, 20, 20))
    write_voc(other, folder2 / f"{T0 + PERIOD}.xml")
    window.open_dir(str(folder2))
    key(window, Qt.Key_D)
    assert not window.carry.pending  # frame 1 has its own labels


def test_with_the_camera_the_robot_box_follows_its_end_effector(make_window, tmp_path):
    from labelimg_rel.demo import write_demo

    demo = write_demo(str(tmp_path / "d"), n=8, width=480, height=270)
    window = make_window(demo["images"], demo["labels"])
    window.load_poses(demo["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.open_image(window.dataset.images[2])  # boxes only; frame 3 is unlabelled
    key(window, Qt.Key_D)
    assert window.carry.pending
    key(window, Qt.Key_Return)
    moved = next(b for b in window.doc.ann.boxes.values() if b.label == "robot manipulator")
    truth = read_voc(os.path.join(demo["truth"], window.current[:-4] + ".xml"))
    on_arm = next(b for b in truth.boxes.values() if b.label == "robot manipulator")
    assert max(abs(a - b) for a, b in zip(moved.rect, on_arm.rect, strict=True)) <= 2
    assert {r.key for r in window.doc.ann.relations.values()} == \
        {r.key for r in truth.relations.values()}  # robot relations follow the end effector


def test_propagated_frames_show_in_the_file_list_until_verified(make_window, tmp_path):
    folder = sequence(tmp_path, 3)
    assert main(["propagate", str(folder)]) == 0
    window = make_window(folder)
    model = window.files_panel.model
    second = f"{T0 + PERIOD}.png"
    assert model.infos[second].propagated
    assert "propagated, check it" in model.data(model.index(1, 0))
    key(window, Qt.Key_D)  # onto frame 1: Space verifies it and steps on
    key(window, Qt.Key_Space)
    assert window.current == f"{T0 + 2 * PERIOD}.png"
    assert xml(folder, 1).verified and not model.infos[second].propagated
