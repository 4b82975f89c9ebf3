"""End-effector clicks belong to the folder they were made in: opening another folder drops
them (and the fit), so clicks on folder A's frames never calibrate folder B's camera, even
where B's frames bear the same names. Opening the same folder again keeps them."""

import os
import shutil

from labelimg_rel.demo import write_demo
from tests.gui_helpers import click


def test_opening_another_folder_drops_the_calibration_clicks(make_window, tmp_path):
    a = write_demo(str(tmp_path / "a"), n=12, width=480, height=270)
    os.remove(a["camera"])
    b_images = str(tmp_path / "b")
    shutil.copytree(a["images"], b_images)  # same frame names, another folder
    window = make_window(a["images"], a["labels"])
    window.load_poses(a["poses"])
    window.acts.calibrate.trigger()
    panel = window.calibration
    for name in window.dataset.images[:7]:
        window.open_image(name)
        click(window, 200, 120)
    assert len(panel.clicks) == 7 and panel.points.count() == 7
    window.open_dir(a["images"], a["labels"])  # the same folder again: the clicks stay
    assert len(panel.clicks) == 7
    window.open_dir(b_images)
    window.load_poses(a["poses"])
    assert panel.clicks == {} and panel.result is None
    assert panel.points.count() == 0
    assert "0 click(s)" in panel.status.text()
    window.open_image(window.dataset.images[0])
    assert not panel.click_marker.isVisible()  # A's click on this name is not shown
