"""Issue 22, items 8 and 18: floats at the ends of their range. A robot position of 1e300 m is
written to the h5 as NaN (unknown) without numpy's overflow warning on stderr; a pose CSV with x
values 1e200 and 1e-200 loads (it was refused with numpy's internal 'zero-size array to
reduction operation minimum')."""

from __future__ import annotations

import numpy as np
import pytest
from fuzz_corpus import POSE_HEADER, T0, png_bytes, voc
from fuzz_runner import cli_env, problems, run_cli


def test_sgg_export_writes_an_out_of_range_robot_position_as_unknown(tmp_path):
    h5py = pytest.importorskip("h5py")
    folder = tmp_path / "frames"
    folder.mkdir()
    (folder / "a.png").write_bytes(png_bytes())
    (folder / "a.xml").write_text(voc(extra="<robot_position><x>1e300</x><y>-1e300</y>"
                                            "<z>0.25</z></robot_position>"), encoding="utf-8")
    res = run_cli("export", ["export", "vg", folder, "--sgg", "-o", tmp_path / "out"],
                  cli_env(tmp_path))
    assert not problems(res), problems(res)
    with h5py.File(tmp_path / "out" / "VG-SGG-with-attri.h5", "r") as h5:
        row = h5["robot_positions"][0]
    assert np.isnan(row[0]) and np.isnan(row[1]) and row[2] == np.float32(0.25)


@pytest.mark.parametrize("header", [POSE_HEADER, "timestamp,x,y,z\n"])
def test_pose_file_with_tiny_and_huge_values_loads(tmp_path, header):
    frames = tmp_path / "frames"
    frames.mkdir()
    (frames / f"{T0}.png").write_bytes(png_bytes())
    cols = header.count(",") + 1 - 3  # the stamp columns
    rows = "".join(f"{','.join([str(T0 + k * 10_000_000)] * cols)},{x},0.1,0.2\n"
                   for k, x in enumerate(("1e200", "1e-200", "1e200", "1e-200")))
    poses = tmp_path / "poses.csv"
    poses.write_text(header + rows, encoding="utf-8")
    res = run_cli("poses", ["poses", "check", frames, poses], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 0, res.stdout + res.stderr
    assert "zero-size" not in res.stderr
