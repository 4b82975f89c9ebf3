"""Each image folder keeps its own save dir and pose file: switching folders or relaunching never
pairs one folder's images with another folder's annotations or poses.

Two datasets A and B have images with the SAME file names and different save dirs.
"""

import os

from PyQt5.QtCore import Qt

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.gui.app import create_window
from labelimg_rel.model import ImageAnnotation
from tests.conftest import make_image
from tests.e2e.test_close_when_save_fails import snapshot
from tests.gui_helpers import Answers, draw_box, key

T0 = 1650000000000000000
NAMES = [f"{T0}.png", f"{T0 + 100_000_000}.png"]


def dataset(root, label: str | None, poses: bool) -> dict:
    """images/ (NAMES), labels/ (the first image labelled ``label``), optional poses.csv."""
    images, labels = root / "images", root / "labels"
    for name in NAMES:
        make_image(images / name, (400, 300))
    labels.mkdir(parents=True)
    if label:
        ann = ImageAnnotation(filename=NAMES[0], width=400, height=300)
        ann.add_box(label, (10, 10, 100, 100))
        write_voc(ann, labels / (os.path.splitext(NAMES[0])[0] + ".xml"))
    out = {"root": root, "images": images, "labels": labels, "poses": None}
    if poses:
        out["poses"] = root / "poses.csv"
        out["poses"].write_text("timestamp,x,y,z\n" + "".join(
            f"{T0 + i * 50_000_000},0.5,{i / 10},0.3\n" for i in range(4)))
    return out


def two_datasets(tmp_path) -> tuple[dict, dict]:
    return (dataset(tmp_path / "A", "red container", poses=True),
            dataset(tmp_path / "B", None, poses=False))


def open_dir_from_menu(window, folder) -> None:
    answers = Answers(folder)
    window.acts.open_dir.trigger()
    assert answers.done, answers.seen
    window.files_panel.model.finish_scan()


def labels_on_screen(window) -> list[str]:
    return sorted(b.label for b in window.doc.ann.boxes.values())


def test_open_dir_takes_the_folders_own_save_dir_and_drops_other_poses(make_window, tmp_path):
    a, b = two_datasets(tmp_path)
    window = make_window(b["images"], b["labels"])  # B was once opened with its save dir
    window.open_dir(str(a["images"]), str(a["labels"]))
    assert window.load_poses(str(a["poses"]))
    assert labels_on_screen(window) == ["red container"]
    a_before = snapshot(a["root"])

    open_dir_from_menu(window, b["images"])  # File → Open Dir, nothing else chosen
    assert window.dataset.save_dir == str(b["labels"])
    assert window.current == NAMES[0] and labels_on_screen(window) == []  # B's, not A's
    assert window.pose_panel.track is None and window.session.poses_path is None
    assert not any("robot" in line for line in window.view.overlay_lines)
    draw_box(window, "yel")
    key(window, Qt.Key_D)  # autosave into B's save dir
    saved = b["labels"] / (os.path.splitext(NAMES[0])[0] + ".xml")
    ann = read_voc(saved)
    assert [x.label for x in ann.boxes.values()] == ["yellow container"]
    assert ann.robot_position is None  # A's poses were not applied to B
    assert snapshot(a["root"]) == a_before  # A byte-identical

    open_dir_from_menu(window, a["images"])  # back to A: its save dir and pose file return
    assert window.dataset.save_dir == str(a["labels"])
    assert window.session.poses_path == str(a["poses"])
    assert window.pose_panel.track is not None
    assert labels_on_screen(window) == ["red container"]


def test_a_folder_never_opened_saves_beside_its_images(make_window, tmp_path):
    a, b = two_datasets(tmp_path)
    window = make_window(a["images"], a["labels"])
    open_dir_from_menu(window, b["images"])
    assert window.dataset.save_dir == str(b["images"])  # not A's labels
    assert window.dataset.annotation_path(NAMES[0]) is None


def test_status_bar_names_image_dir_save_dir_and_pose_file(make_window, tmp_path):
    a, _ = two_datasets(tmp_path)
    window = make_window(a["images"], a["labels"])
    window.load_poses(str(a["poses"]))
    label = window.session.label
    assert label.text().startswith("Images: ") and "Save: " in label.text()
    assert "Poses: " in label.text() and "poses.csv" in label.text()
    tip = label.toolTip()
    assert str(a["images"]) in tip and str(a["labels"]) in tip and str(a["poses"]) in tip
    assert label.sizeHint().width() < 700  # fits beside the zoom at 1366x768


def relaunch(qtbot):
    window = create_window()  # no arguments: the folder open at the last exit
    qtbot.addWidget(window)
    window.files_panel.model.finish_scan()
    return window


def test_relaunch_pairs_the_last_folder_with_its_own_save_dir(make_window, qtbot, tmp_path):
    a, b = two_datasets(tmp_path)
    window = make_window(a["images"], a["labels"])
    window.load_poses(str(a["poses"]))
    window.open_dir(str(b["images"]), str(b["labels"]))
    c = tmp_path / "C" / "images"  # a third folder, never given a save dir
    for name in NAMES:
        make_image(c / name, (400, 300))
    window.open_dir(str(c))
    assert window.dataset.save_dir == str(c)
    window.close()

    again = relaunch(qtbot)
    assert again.dataset.image_dir == str(c) and again.dataset.save_dir == str(c)
    assert again.session.poses_path is None
    again.open_dir(str(b["images"]))
    again.close()

    third = relaunch(qtbot)
    assert third.dataset.image_dir == str(b["images"])
    assert third.dataset.save_dir == str(b["labels"]) and third.pose_panel.track is None
    third.open_dir(str(a["images"]))
    assert third.dataset.save_dir == str(a["labels"])
    assert third.session.poses_path == str(a["poses"]) and third.pose_panel.track is not None
    third.close()
    for w in (again, third):
        w.loader.shutdown()


def test_a_remembered_pose_file_that_is_gone_is_not_loaded(make_window, tmp_path):
    a, b = two_datasets(tmp_path)
    window = make_window(a["images"], a["labels"])
    window.load_poses(str(a["poses"]))
    window.open_dir(str(b["images"]))
    os.unlink(a["poses"])
    window.open_dir(str(a["images"]))
    assert window.pose_panel.track is None and window.session.poses_path is None
    assert "pose file" in window.statusBar().currentMessage()


def test_an_empty_folder_shows_nothing_of_the_previous_one(make_window, tmp_path):
    a, _b = two_datasets(tmp_path)
    empty = tmp_path / "empty"
    empty.mkdir()
    window = make_window(a["images"], a["labels"])
    assert labels_on_screen(window) == ["red container"]
    a_before = snapshot(a["root"])
    assert window.open_dir(str(empty))
    assert window.current is None and window.doc.ann is None
    assert not window.scene.boxes and window.relations_panel.model.rowCount() == 0
    assert "no image" in window.windowTitle()
    assert window.statusBar().currentMessage().startswith("No images (")
    assert f"in {empty}: Ctrl+U opens another folder" in window.statusBar().currentMessage()
    for k in (Qt.Key_D, Qt.Key_A, Qt.Key_W, Qt.Key_G, Qt.Key_Space, Qt.Key_N, Qt.Key_R):
        key(window, k)  # nothing to act on: nothing happens, nothing is written
    key(window, Qt.Key_S, Qt.ControlModifier)
    assert os.listdir(empty) == [] and snapshot(a["root"]) == a_before
