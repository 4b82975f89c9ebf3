"""The export writes the robot positions the pose dock shows: its tolerance, clock offset and
interpolation travel with the export (they once stayed in the widget)."""

import json

import pytest

from tests.gui_helpers import export_from_menu


def exported(window, out) -> list[dict]:
    export_from_menu(window, out)
    return json.loads((out / "image_data.json").read_text())


def test_dock_offset_unmatches_the_export_too(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.offset.setValue(5000.0)  # past the end of the pose file
    assert window.pose_panel.values["summary"].text() == "0 / 6 images"
    data = exported(window, tmp_path / "vg")
    assert len(data) == 5 and not any(d["robot_position"] for d in data)


def test_dock_interpolation_is_exported(make_window, demo_data, tmp_path):
    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    session = window.pose_panel.session
    nearest = {n: session.position_for(n) for n in session.names}
    window.pose_panel.interpolate.setChecked(True)
    data = exported(window, tmp_path / "vg")
    moved = 0
    for d in data:
        shown = session.position_for(d["file_name"])
        assert (d["robot_position"]["x"], d["robot_position"]["z"]) == \
            pytest.approx((shown.x, shown.z), abs=1e-12)
        moved += shown.x != nearest[d["file_name"]].x
    assert moved  # interpolation changed what is written, as it changed what is shown


def test_the_command_line_exports_the_same_sync_as_the_window(make_window, demo_data, tmp_path,
                                                             capsys):
    from labelimg_rel.cli import main

    window = make_window(demo_data["images"], demo_data["labels"])
    window.load_poses(demo_data["poses"])
    window.pose_panel.interpolate.setChecked(True)
    window.pose_panel.offset.setValue(3.0)
    gui = exported(window, tmp_path / "gui")
    assert main(["export", "vg", demo_data["images"], "--save-dir", demo_data["labels"],
                 "-o", str(tmp_path / "cli"), "--poses", demo_data["poses"], "--interpolate",
                 "--offset-ms", "3"]) == 0
    cli = json.loads((tmp_path / "cli" / "image_data.json").read_text())
    assert [d["robot_position"] for d in cli] == [d["robot_position"] for d in gui]
    assert main(["export", "vg", demo_data["images"], "-o", str(tmp_path / "x"),
                 "--tolerance-ms", "nan"]) == 2
    assert "--tolerance-ms must be" in capsys.readouterr().err
