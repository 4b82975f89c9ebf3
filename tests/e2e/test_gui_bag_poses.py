"""File → Load Robot Poses takes a ROS bag: with several pose topics the window asks which,
as a user picks it (keys in the picker), and the positions shown are the chosen topic's."""

import numpy as np
import pytest
from PyQt5.QtCore import Qt

pytest.importorskip("rosbags")

from tests.conftest import make_image
from tests.gui_helpers import answer_next_dialog
from tests.unit.test_rosbag_poses import T0, BagWriter, trajectory


def two_topic_bag(path):
    with BagWriter(path, "ros1") as w:
        for k in range(50):
            ns = T0 + k * 20_000_000
            xyz = trajectory(np.array([k]))[0]
            w.write("/arm_pose", w.pose(ns, xyz), ns)
            w.write("/camera_pose", w.pose(ns, (9.0, 9.0, 9.0)), ns)


def test_the_window_asks_which_pose_topic(make_window, tmp_path):
    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    frame = T0 + 10 * 20_000_000
    make_image(tmp_path / "img" / f"{frame}.png", (64, 48))
    window = make_window(tmp_path / "img")
    seen = answer_next_dialog(keys=(Qt.Key_Return,))  # the first choice: /arm_pose
    assert window.load_poses(str(bag))
    assert seen == ["Choose the pose topic"]
    pos = window.pose_panel.position_for(f"{frame}.png")
    assert (pos.x, pos.y, pos.z) == pytest.approx(tuple(trajectory(np.array([10]))[0]))


def test_cancelling_the_picker_loads_nothing(make_window, tmp_path):
    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    make_image(tmp_path / "img" / f"{T0}.png", (64, 48))
    window = make_window(tmp_path / "img")
    answer_next_dialog(keys=(Qt.Key_Escape,))
    assert not window.load_poses(str(bag))
    assert window.pose_panel.track is None


def test_a_cancelled_bag_read_loads_nothing(make_window, tmp_path):
    from labelimg_rel.gui.panels.pose_panel import _BagProgress

    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    make_image(tmp_path / "img" / f"{T0}.png", (64, 48))
    window = make_window(tmp_path / "img")
    with _BagProgress(window, str(bag)) as progress:
        assert progress(10, 100)
        progress.dialog.cancel()
        assert not progress(20, 100)  # the reader raises ReadCancelled on False
    with _BagProgress(window, str(tmp_path / "poses.csv")) as progress:
        assert progress is None  # text files need no dialog


def test_the_terminal_progress_line_stays_out_of_pipes(tmp_path, capsys):
    from labelimg_rel.cli import main

    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    make_image(tmp_path / "img" / f"{T0}.png", (64, 48))
    assert main(["poses", "check", str(tmp_path / "img"), str(bag), "--topic", "/arm_pose"]) == 0
    assert "\r" not in capsys.readouterr().err


def _no_picker(monkeypatch):
    from labelimg_rel.gui.panels import pose_panel

    def refuse(*_args, **_kwargs):
        raise AssertionError("the topic picker opened")

    monkeypatch.setattr(pose_panel, "ask_bag_pick", refuse)


def test_the_picked_topic_is_remembered_with_the_folder(make_window, tmp_path, monkeypatch):
    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    frame = T0 + 10 * 20_000_000
    make_image(tmp_path / "img" / f"{frame}.png", (64, 48))
    make_image(tmp_path / "other" / "x.png", (64, 48))
    window = make_window(tmp_path / "img")
    answer_next_dialog(keys=(Qt.Key_Down, Qt.Key_Return))  # the second: /camera_pose
    assert window.load_poses(str(bag))
    assert window.pose_panel.position_for(f"{frame}.png").x == 9.0
    assert window.open_dir(str(tmp_path / "other"))  # another folder: its own (no) poses
    assert window.pose_panel.track is None
    _no_picker(monkeypatch)
    assert window.open_dir(str(tmp_path / "img"))  # back: the bag and its topic, unasked
    assert window.pose_panel.position_for(f"{frame}.png").x == 9.0


def test_the_command_line_names_the_topic(qtbot, isolated_settings, tmp_path, monkeypatch,
                                          capsys):
    from labelimg_rel.cli import main
    from labelimg_rel.gui.app import create_window

    bag = tmp_path / "run.bag"
    two_topic_bag(bag)
    frame = T0 + 10 * 20_000_000
    make_image(tmp_path / "img" / f"{frame}.png", (64, 48))
    _no_picker(monkeypatch)
    window = create_window(str(tmp_path / "img"), poses_file=str(bag),
                           pose_pick={"topic": "/arm_pose"})
    qtbot.addWidget(window)
    pos = window.pose_panel.position_for(f"{frame}.png")
    assert (pos.x, pos.y, pos.z) == pytest.approx(tuple(trajectory(np.array([10]))[0]))
    window.loader.shutdown()
    csv = tmp_path / "poses.csv"
    csv.write_text("stamp,x,y,z\n")
    for argv, said in ((["--poses", str(csv), "--topic", "/arm_pose"], "pick within a ROS bag"),
                       (["--topic", "/arm_pose"], "pick within a ROS bag"),
                       (["--poses", str(tmp_path / "gone.bag")], "no such file or bag")):
        capsys.readouterr()
        assert main(argv) == 2, argv
        assert said in capsys.readouterr().err
