"""Pose CSVs as users make them: pandas/rosbags-dataframe indexes (ISO date-times or float
seconds in an unnamed first column), ';' and tab delimiters, Excel's BOM and CRLF; and
--record-time refused where a file has no record time."""

import datetime

import numpy as np
import pytest

from labelimg_rel.cli import main
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.poses import load_poses, parse_iso_ns

T0 = 1_650_000_000_123_456_789
STAMPS = [T0 + i * 10_000_007 for i in range(6)]
XYZ = [(0.1 * i, -0.2, 0.3 + 0.01 * i) for i in range(6)]


def iso(ns: int, sep: str = " ") -> str:
    day = datetime.datetime.fromtimestamp(ns // 10**9, datetime.timezone.utc)
    return day.strftime(f"%Y-%m-%d{sep}%H:%M:%S") + f".{ns % 10**9:09d}"


def write(path, header: str, rows: list[str], newline: str = "\n", bom: bool = False) -> str:
    with open(path, "w", encoding="utf-8-sig" if bom else "utf-8", newline="") as fh:
        fh.write(newline.join([header, *rows]) + newline)
    return str(path)


def check(track, stamps=STAMPS) -> None:
    assert track.stamps_ns.tolist() == stamps
    np.testing.assert_allclose(track.xyz, XYZ)


def test_rosbags_dataframe_iso_index_is_the_record_time(tmp_path):
    rows = [f"{iso(t + 3_000_000)},{t // 10**9},{t % 10**9},{x},{y},{z}"
            for t, (x, y, z) in zip(STAMPS, XYZ, strict=True)]
    path = write(tmp_path / "df.csv", ",header.stamp.sec,header.stamp.nanosec,"
                 "pose.position.x,pose.position.y,pose.position.z", rows)
    check(load_poses(path))  # header stamps by default
    check(load_poses(path, stamp="record"), [t + 3_000_000 for t in STAMPS])  # exact ns


def test_index_only_files_iso_and_float_seconds(tmp_path):
    rows = [f"{iso(t, 'T')},{x},{y},{z}" for t, (x, y, z) in zip(STAMPS, XYZ, strict=True)]
    check(load_poses(write(tmp_path / "iso.csv", ",x,y,z", rows)))
    rows = [f"{t // 10**9}.{t % 10**9:09d},{x},{y},{z}"
            for t, (x, y, z) in zip(STAMPS, XYZ, strict=True)]
    check(load_poses(write(tmp_path / "sec.csv", "Unnamed: 0,x,y,z", rows)))


@pytest.mark.parametrize("delim,newline,bom", [(";", "\n", False), ("\t", "\n", False),
                                               (",", "\r\n", True), (";", "\r\n", True)])
def test_delimiters_bom_and_crlf(tmp_path, delim, newline, bom):
    rows = [delim.join(map(str, (t, x, y, z))) for t, (x, y, z) in zip(STAMPS, XYZ, strict=True)]
    check(load_poses(write(tmp_path / "p.csv", delim.join(["timestamp", "x", "y", "z"]), rows,
                           newline, bom)))


def test_record_time_is_refused_without_a_record_time(tmp_path, capsys):
    rows = [f"{t // 10**9},{t % 10**9},{x},{y},{z}" for t, (x, y, z) in zip(STAMPS, XYZ,
                                                                              strict=True)]
    path = write(tmp_path / "ros2.csv", "header.stamp.sec,header.stamp.nanosec,pose.position.x,"
                 "pose.position.y,pose.position.z", rows)
    with pytest.raises(AnnotationFileError, match="no record time"):
        load_poses(path, stamp="record")
    images = tmp_path / "img"
    images.mkdir()
    (images / f"{STAMPS[0]}.png").write_bytes(b"")
    assert main(["poses", "check", str(images), path, "--record-time"]) == 2
    assert "no record time column" in capsys.readouterr().err


def test_iso_parsing_is_exact_and_zone_aware():
    assert parse_iso_ns("2022-04-15 05:20:00.125429241") == 1_650_000_000_125_429_241
    assert parse_iso_ns("2022-04-15T07:20:00.125429241+02:00") == \
        parse_iso_ns("2022-04-15 05:20:00.125429241Z")
    with pytest.raises(ValueError):
        parse_iso_ns("15/04/2022 05:20")
