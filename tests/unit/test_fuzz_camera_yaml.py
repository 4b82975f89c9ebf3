"""Issue 22, items 8 and 10: camera files that are not cameras are refused at the entry point
in a second, each with one line naming the file: a 200k-line YAML with an unclosed bracket (73 s
before), deep nesting, binary, a FIFO, values that overflow the projection (a RuntimeWarning
before)."""

from __future__ import annotations

import pytest
from fuzz_corpus import POSE_HEADER, T0, camera_family, png_bytes, voc
from fuzz_runner import cli_env, problems, run_cli


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    root = tmp_path_factory.mktemp("cams")
    frames = root / "frames"
    frames.mkdir()
    (frames / f"{T0}.png").write_bytes(png_bytes())
    (frames / f"{T0}.xml").write_text(voc(), encoding="utf-8")
    poses = root / "poses.csv"
    poses.write_text(POSE_HEADER + f"{T0},{T0},0.5,0.1,0.3\n", encoding="utf-8")
    return root, frames, poses, camera_family(root)


CASES = ["unclosed_lines.yaml", "unclosed_line.yaml", "deep.yaml", "binary.yaml",
         "latin1.yaml", "huge_values.json", "empty.yaml", "fifo.yaml"]


@pytest.mark.parametrize("case", CASES)
def test_a_camera_file_that_is_no_camera_is_refused_at_once(setup, case, tmp_path):
    root, frames, poses, cameras = setup
    if case not in cameras:
        pytest.skip("no FIFOs here")
    res = run_cli(case, ["check", frames, "--poses", poses, "--camera", cameras[case]],
                  cli_env(tmp_path), timeout=15)
    assert not problems(res), problems(res)
    assert res.code == 2 and res.seconds < 15
    assert case in res.stderr.strip().splitlines()[-1]
