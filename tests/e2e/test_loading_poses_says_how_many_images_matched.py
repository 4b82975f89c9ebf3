"""File → Load Robot Poses… said 'Loaded 131 poses (rostopic-pose)': an internal layout code,
not whether the poses fit the folder's images. The status bar now says how many of the images
matched a pose (the session label beside it names the file)."""

from pathlib import Path

from gui_helpers import Answers


def test_loading_poses_says_how_many_images_matched(make_window, demo_data):
    window = make_window(demo_data["images"], demo_data["labels"])
    answers = Answers(Path(demo_data["poses"]))
    window.acts.poses.trigger()
    assert answers.done, answers.seen
    n = len(window.dataset.images)
    said = window.statusBar().currentMessage()
    assert said == f"Loaded {len(window.poses.track)} poses: {n} of {n} images matched"
