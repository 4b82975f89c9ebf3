"""Every pose layout users have loads, from its exact header; bad input is reported, not fatal."""

import numpy as np
import pytest

from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.poses import load_poses, parse_stamp
from labelimg_rel.pose_track import LoadReport

T0 = 1650000000_000000000
ROWS = [(T0 + i * 10_000_000, 0.5 + i / 100, -0.1 - i / 100, 0.3) for i in range(5)]


def secs(ns: int) -> str:
    return f"{ns // 10**9}.{ns % 10**9:09d}"


def layouts():
    q = "0.0,0.0,0.0,1.0"
    out = {}
    out["rostopic-pose"] = (
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.pose.position.x,"
        "field.pose.position.y,field.pose.position.z,field.pose.orientation.x,"
        "field.pose.orientation.y,field.pose.orientation.z,field.pose.orientation.w\n"
        + "".join(f"{t + 2_000_000},{i},{t},base_link,{x},{y},{z},{q}\n"
                  for i, (t, x, y, z) in enumerate(ROWS)))
    out["rostopic-transform"] = (
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.child_frame_id,"
        "field.transform.translation.x,field.transform.translation.y,"
        "field.transform.translation.z,field.transform.rotation.x,field.transform.rotation.y,"
        "field.transform.rotation.z,field.transform.rotation.w\n"
        + "".join(f"{t + 2_000_000},{i},{t},base_link,tool,{x},{y},{z},{q}\n"
                  for i, (t, x, y, z) in enumerate(ROWS)))
    out["rostopic-odometry"] = (
        "%time,field.header.seq,field.header.stamp,field.header.frame_id,field.child_frame_id,"
        "field.pose.pose.position.x,field.pose.pose.position.y,field.pose.pose.position.z,"
        "field.pose.pose.orientation.x,field.pose.pose.orientation.y,"
        "field.pose.pose.orientation.z,field.pose.pose.orientation.w\n"
        + "".join(f"{t + 2_000_000},{i},{t},odom,base,{x},{y},{z},{q}\n"
                  for i, (t, x, y, z) in enumerate(ROWS)))
    out["rostopic-kortex"] = (
        "%time,field.base.arm_state,field.base.tool_pose_x,field.base.tool_pose_y,"
        "field.base.tool_pose_z,field.base.tool_pose_theta_x\n"
        + "".join(f"{t},1,{x},{y},{z},90.0\n" for t, x, y, z in ROWS))
    out["bagpy"] = (
        "Time,header.seq,header.stamp.secs,header.stamp.nsecs,header.frame_id,pose.position.x,"
        "pose.position.y,pose.position.z,pose.orientation.x,pose.orientation.y,"
        "pose.orientation.z,pose.orientation.w\n"
        + "".join(f"{secs(t + 2_000_000)},{i},{t // 10**9},{t % 10**9},base_link,{x},{y},{z},{q}\n"
                  for i, (t, x, y, z) in enumerate(ROWS)))
    out["ros2"] = (
        "timestamp,header.stamp.sec,header.stamp.nanosec,header.frame_id,pose.position.x,"
        "pose.position.y,pose.position.z\n"
        + "".join(f"{t + 2_000_000},{t // 10**9},{t % 10**9},base_link,{x},{y},{z}\n"
                  for t, x, y, z in ROWS))
    out["tum"] = ("# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
                  + "".join(f"{secs(t)} {x} {y} {z} 0 0 0 1\n" for t, x, y, z in ROWS))
    out["euroc"] = (
        "#timestamp [ns], p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
        "q_RS_y [], q_RS_z []\n"
        + "".join(f"{t}, {x}, {y}, {z}, 1, 0, 0, 0\n" for t, x, y, z in ROWS))
    out["plain"] = "timestamp,x,y,z\n" + "".join(f"{t},{x},{y},{z}\n" for t, x, y, z in ROWS)
    return out


@pytest.mark.parametrize("layout", sorted(layouts()))
def test_each_layout_loads_with_exact_ns_stamps(tmp_path, layout):
    path = tmp_path / f"{layout}.csv"
    path.write_text(layouts()[layout])
    track = load_poses(path)
    assert track.layout == layout
    assert track.stamps_ns.dtype == np.int64
    assert track.stamps_ns.tolist() == [t for t, *_ in ROWS]  # header stamp, not record time
    np.testing.assert_allclose(track.xyz, [r[1:] for r in ROWS])
    assert track.report.skipped == 0


def test_record_time_can_be_chosen_instead_of_header_stamp(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text(layouts()["rostopic-pose"])
    track = load_poses(path, stamp="record")
    assert track.stamps_ns.tolist() == [t + 2_000_000 for t, *_ in ROWS]


@pytest.mark.parametrize("text,unit,ns", [
    ("1650000000.123456789", "s", 1650000000123456789),
    ("1650000000.5", "s", 1650000000500000000),
    ("1650000000123456789", "ns", 1650000000123456789),
    ("1650000000123", "ms", 1650000000123000000),
])
def test_stamps_are_parsed_exactly(text, unit, ns):
    assert parse_stamp(text, unit) == ns


def test_unit_from_magnitude_when_the_name_says_nothing(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text("stamp,x,y,z\n" + "".join(f"{t // 1_000_000},{x},{y},{z}\n"
                                               for t, x, y, z in ROWS))
    assert load_poses(path).stamps_ns.tolist() == [t for t, *_ in ROWS]


def test_bad_rows_are_skipped_counted_and_sorted(tmp_path):
    t = [r[0] for r in ROWS]
    path = tmp_path / "p.csv"
    path.write_text("timestamp, x, y, z\n"
                    f"{t[2]}, 1, 2, 3\n"
                    f"{t[0]}, 1, 2, 3\n"
                    f"{t[1]}, abc, 2, 3\n"
                    f"{t[3]}, nan, 2, 3\n"
                    f"{t[4]}, 1\n"
                    f"{t[0]}, 9, 9, 9\n"
                    f"{t[1]}, 1, 2, 3\n")
    track = load_poses(path)
    rep = track.report
    assert track.stamps_ns.tolist() == [t[0], t[1], t[2]]
    assert track.xyz[0].tolist() == [1, 2, 3]  # first of the duplicates kept
    assert rep.skipped == 3 and rep.first_skipped_lines == [4, 5, 6]
    assert rep.duplicates == 1 and rep.unsorted >= 1
    assert "3 bad rows skipped (lines 4, 5 and 6)" in rep.summary()


def test_leading_index_column_and_headerless_tum(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text(",Time,pose.position.x,pose.position.y,pose.position.z\n"
                    + "".join(f"{i},{secs(t)},{x},{y},{z}\n"
                              for i, (t, x, y, z) in enumerate(ROWS)))
    assert len(load_poses(path)) == 5
    tum = tmp_path / "traj.txt"
    tum.write_text("".join(f"{secs(t)} {x} {y} {z} 0 0 0 1\n" for t, x, y, z in ROWS))
    assert load_poses(tum).stamps_ns.tolist() == [t for t, *_ in ROWS]


@pytest.mark.parametrize("content,reason", [
    ("time,a,b,c\n1,2,3,4\n", "no position columns"),
    ("", "empty"),
    (b"\x00\x01ROSBAG", "binary"),
    ("timestamp,x,y,z\nfoo,bar,baz,qux\n", "no usable pose rows"),
])
def test_unusable_files_give_a_clear_error(tmp_path, content, reason):
    path = tmp_path / "p.csv"
    path.write_bytes(content if isinstance(content, bytes) else content.encode())
    with pytest.raises(AnnotationFileError, match=reason) as info:
        load_poses(path)
    if reason == "no position columns":
        assert "time, a, b, c" in str(info.value)  # lists the columns it saw


def test_an_oversized_file_is_refused_with_a_reason_not_loaded_whole(tmp_path):
    path = tmp_path / "p.csv"
    path.write_text(layouts()["plain"])
    with pytest.raises(AnnotationFileError, match="more than 3 pose rows; split the file"):
        load_poses(path, max_rows=3)


def test_one_bad_row_is_named_by_its_line(tmp_path):
    """'1 bad rows skipped (first at lines 2)' read as a typo; one row is named as one."""
    t = [r[0] for r in ROWS]
    path = tmp_path / "p.csv"
    path.write_text("timestamp, x, y, z\n" f"{t[0]}, abc, 2, 3\n" f"{t[1]}, 1, 2, 3\n")
    assert "1 bad row skipped (line 2)" in load_poses(path).report.summary()


def test_bad_rows_are_named_first_at_line_when_more_were_skipped(tmp_path):
    """"first at lines 2" read as a typo: the lines are listed as English lists them, and
    "first" only when more rows were skipped than are named."""
    t = [r[0] for r in ROWS]
    path = tmp_path / "p.csv"
    path.write_text("timestamp, x, y, z\n" + "".join(f"{t[0]}, abc, 2, 3\n" for _ in range(7))
                    + f"{t[1]}, 1, 2, 3\n")
    summary = load_poses(path).report.summary()
    assert "7 bad rows skipped (first at lines 2, 3, 4, 5 and 6)" in summary
    report = LoadReport(skipped=4, first_skipped_lines=[2])
    assert report.summary() == "0 poses, 4 bad rows skipped (first at line 2)"
    two = LoadReport(skipped=2, first_skipped_lines=[2, 9])
    assert "2 bad rows skipped (lines 2 and 9)" in two.summary()
    assert LoadReport(skipped=3).summary() == "0 poses, 3 bad rows skipped"
