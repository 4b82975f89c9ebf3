"""A bag with several moving tf frames, given with ``--poses BAG``: the window is on screen
first, and the question comes up inside it, in the window's words (no --frame), with the tree
of frames shown and a choice of the frame the position is given in."""

import time

import numpy as np
import pytest
from PyQt5.QtCore import Qt, QTimer
from PyQt5.QtTest import QTest
from PyQt5.QtWidgets import QApplication, QLabel, QTreeWidget

pytest.importorskip("rosbags")

from labelimg_rel.gui.app import create_window
from labelimg_rel.gui.panels.bag_picker import FRAME_TITLE, BagPickDialog
from tests.conftest import make_image
from tests.unit.test_rosbag_poses import T0, BagWriter, trajectory

PERIOD = 20_000_000
WORLD_TO_BASE = (1.0, 2.0, 0.0)


def two_frame_bag(path) -> None:
    """world -> base_link fixed; base_link -> tool0 (the arm) and base_link -> camera_link
    both moving on /tf."""
    identity = (0.0, 0.0, 0.0, 1.0)
    with BagWriter(path, "ros1") as w:
        w.write("/tf_static", w.tf(w.transform(T0, "world", "base_link", WORLD_TO_BASE,
                                               identity)), T0)
        for k in range(60):
            ns = T0 + k * PERIOD
            arm = tuple(float(v) for v in trajectory(np.array([k]))[0])
            w.write("/tf", w.tf(w.transform(ns, "base_link", "tool0", arm, identity),
                                w.transform(ns, "base_link", "camera_link", (9.0, 9.0, 9.0),
                                            identity)), ns)


def _tree_paths(tree: QTreeWidget) -> set[tuple[str, ...]]:
    out = set()

    def walk(item, path) -> None:
        path = (*path, item.text(0))
        out.add(path)
        for i in range(item.childCount()):
            walk(item.child(i), path)

    for i in range(tree.topLevelItemCount()):
        walk(tree.topLevelItem(i), ())
    return out


def _pick(seen: dict, frame: str, reference: str) -> None:
    """As a user: read the dialog, click the frame in the tree, choose the reference, OK."""
    deadline = time.monotonic() + 10  # a dialog that never came is not answered later

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, BagPickDialog):
            if time.monotonic() < deadline:
                QTimer.singleShot(10, act)
            return
        main = dlg.parentWidget()
        seen.update(title=dlg.windowTitle(), parent=main, parent_shown=main.isVisible(),
                    text=" ".join(lab.text() for lab in dlg.findChildren(QLabel)),
                    tree=_tree_paths(dlg.tree))
        target = dlg.tree.findItems(frame, Qt.MatchExactly | Qt.MatchRecursive)[0]
        rect = dlg.tree.visualItemRect(target)
        QTest.mouseClick(dlg.tree.viewport(), Qt.LeftButton, Qt.NoModifier, rect.center())
        dlg.reference.setCurrentIndex(dlg.reference.findData(reference))
        QTest.keyClick(dlg.tree, Qt.Key_Return)

    QTimer.singleShot(0, act)


def test_the_frame_picker_shows_the_tree_inside_the_shown_window(qtbot, isolated_settings,
                                                                 tmp_path):
    bag = tmp_path / "run.bag"
    two_frame_bag(bag)
    name = f"{T0 + 10 * PERIOD}.png"
    make_image(tmp_path / "img" / name, (64, 48))
    seen: dict = {}
    _pick(seen, "tool0", "base_link")
    window = create_window(str(tmp_path / "img"), poses_file=str(bag), show=True)
    qtbot.addWidget(window)
    try:
        assert seen["title"] == FRAME_TITLE
        assert seen["parent"] is window and seen["parent_shown"]  # over the window, not before
        assert "--" not in seen["text"] and "run.bag" in seen["text"]
        assert ("world", "base_link", "tool0") in seen["tree"]
        assert ("world", "base_link", "camera_link") in seen["tree"]
        pos = window.pose_panel.position_for(name)
        assert (pos.x, pos.y, pos.z) == pytest.approx(tuple(trajectory(np.array([10]))[0]))
        assert window.session.pose_pick == {"frame": "tool0", "reference": "base_link"}
    finally:
        window.close()
        window.loader.shutdown()


def test_the_reference_frame_defaults_to_the_tree_root(make_window, tmp_path):
    bag = tmp_path / "run.bag"
    two_frame_bag(bag)
    name = f"{T0 + 10 * PERIOD}.png"
    make_image(tmp_path / "img" / name, (64, 48))
    window = make_window(tmp_path / "img")
    seen: dict = {}
    _pick(seen, "tool0", None)  # the combo's first entry: the tree's root
    assert window.load_poses(str(bag))
    pos = window.pose_panel.position_for(name)
    expected = trajectory(np.array([10]))[0] + np.array(WORLD_TO_BASE)
    assert (pos.x, pos.y, pos.z) == pytest.approx(tuple(expected))
    assert window.session.pose_pick == {"frame": "tool0"}


def test_the_topic_picker_lists_topics_with_their_type_and_count(make_window, tmp_path):
    from tests.e2e.test_gui_bag_poses import two_topic_bag

    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    make_image(tmp_path / "img" / f"{T0}.png", (64, 48))
    window = make_window(tmp_path / "img")
    seen: dict = {}
    deadline = time.monotonic() + 10

    def act() -> None:
        dlg = QApplication.activeModalWidget()
        if not isinstance(dlg, BagPickDialog):
            if time.monotonic() < deadline:
                QTimer.singleShot(10, act)
            return
        seen["text"] = " ".join(lab.text() for lab in dlg.findChildren(QLabel))
        seen["rows"] = [dlg.topics.item(i).text() for i in range(dlg.topics.count())]
        QTest.keyClick(dlg.topics, Qt.Key_Down)
        QTest.keyClick(dlg.topics, Qt.Key_Return)

    QTimer.singleShot(0, act)
    assert window.load_poses(str(bag))
    assert "--" not in seen["text"]
    assert seen["rows"] == ["/arm_pose   (PoseStamped, 50 messages)",
                            "/camera_pose   (PoseStamped, 50 messages)"]
    assert window.session.pose_pick == {"topic": "/camera_pose"}
