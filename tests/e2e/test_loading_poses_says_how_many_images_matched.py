"""File → Load Robot Poses… said 'Loaded 31 poses (rostopic-pose)': not which file, nor
whether the poses fit the folder's images. The status bar now names the file and how many of
the images matched a pose."""

from pathlib import Path

from gui_helpers import Answers


def test_loading_poses_says_how_many_images_matched(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    answers = Answers(Path(demo_data["poses"]))
    window.acts.poses.trigger()
    assert answers.done, answers.seen
    n = len(window.dataset.images)
    said = window.statusBar().currentMessage()
    assert said.startswith(f"Loaded {len(window.poses.track)} poses from poses.csv: "
                           f"{n} of {n} images matched ("), said
