"""Issue 22, items 7 and 13: ROS 2 recordings written with rosbags' own writer, then truncated
(a .mcap cut to 8 bytes raised TypeError inside rosbags, a .db3 missing its last 100 bytes
apsw.CorruptError). Every bag command answers in one line, exit 2, and ``extract`` leaves no
frames behind, so its re-run is not refused."""

from __future__ import annotations

import pytest
from fuzz_corpus import T0, png_bytes, tree_digest, truncated_bags, voc
from fuzz_runner import cli_env, problems, run_cli

pytest.importorskip("rosbags")
BAGS = ["mcap_8", "mcap_half", "db3_tail", "db3_half", "folder_db3_tail"]


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp("bags")
    frames = root / "frames"
    frames.mkdir()
    for k in range(3):
        (frames / f"{T0 + k * 100_000_000}.png").write_bytes(png_bytes())
        (frames / f"{T0 + k * 100_000_000}.xml").write_text(voc(), encoding="utf-8")
    return root, frames, truncated_bags(root / "bags")


@pytest.mark.parametrize("bag", BAGS)
def test_every_bag_command_refuses_a_truncated_recording_in_one_line(bags, bag, tmp_path):
    root, frames, paths = bags
    path = paths[bag]
    out = tmp_path / "frames_out"
    runs = {"topics": ["poses", "topics", path],
            "extract": ["extract", path, "--topic", "/cam", "-o", out],
            "poses-check": ["poses", "check", frames, path, "--topic", "/pose"],
            "stats": ["stats", frames, "--poses", path, "--topic", "/pose"],
            "export": ["export", "vg", frames, "--poses", path, "--topic", "/pose", "-o",
                       tmp_path / "vg"]}
    before = tree_digest(root)
    for name, argv in runs.items():
        res = run_cli(f"{bag}-{name}", argv, cli_env(tmp_path))
        assert not problems(res), problems(res)
        if name == "topics" and res.code == 0:
            continue  # the topic list is in the intact part of the file
        assert res.code == 2, (name, res.stdout, res.stderr)
        assert str(path) in res.stderr.strip().splitlines()[-1]
    assert not out.exists()  # extract wrote nothing it could not finish
    assert not (tmp_path / "vg").exists()
    assert tree_digest(root) == before
