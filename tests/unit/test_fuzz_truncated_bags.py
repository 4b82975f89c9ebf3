"""Issue 22, items 7 and 13: ROS 2 recordings written with rosbags' own writer, then truncated
(a .mcap cut to 8 bytes raised TypeError inside rosbags, a .db3 missing its last 100 bytes
apsw.CorruptError). Every bag command answers in one line, exit 2, and ``extract`` leaves no
frames behind, so its re-run is not refused.

One case per (recording, command), each one process: a case is a few seconds even on a loaded
machine (the five commands of one recording in one case took up to 58 s at load 11)."""

from __future__ import annotations

import pytest
from fuzz_corpus import T0, png_bytes, tree_digest, truncated_bags, voc
from fuzz_runner import cli_env, problems, run_cli

pytest.importorskip("rosbags")
BAGS = ["mcap_8", "mcap_half", "db3_tail", "db3_half", "folder_db3_tail"]
COMMANDS = ["topics", "extract", "poses-check", "stats", "export"]


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp("bags")
    frames = root / "frames"
    frames.mkdir()
    for k in range(3):
        (frames / f"{T0 + k * 100_000_000}.png").write_bytes(png_bytes())
        (frames / f"{T0 + k * 100_000_000}.xml").write_text(voc(), encoding="utf-8")
    return root, frames, truncated_bags(root / "bags")


def _argv(command: str, path, frames, out, vg) -> list[object]:
    return {"topics": ["poses", "topics", path],
            "extract": ["extract", path, "--topic", "/cam", "-o", out],
            "poses-check": ["poses", "check", frames, path, "--topic", "/pose"],
            "stats": ["stats", frames, "--poses", path, "--topic", "/pose"],
            "export": ["export", "vg", frames, "--poses", path, "--topic", "/pose", "-o",
                       vg]}[command]


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("bag", BAGS)
def test_every_bag_command_refuses_a_truncated_recording_in_one_line(bags, bag, command,
                                                                      tmp_path):
    root, frames, paths = bags
    path = paths[bag]
    out, vg = tmp_path / "frames_out", tmp_path / "vg"
    before = tree_digest(root)
    res = run_cli(f"{bag}-{command}", _argv(command, path, frames, out, vg), cli_env(tmp_path))
    assert not problems(res), problems(res)
    if not (command == "topics" and res.code == 0):  # a topic list may be in the intact part
        assert res.code == 2, (res.stdout, res.stderr)
        assert str(path) in res.stderr.strip().splitlines()[-1]
    assert not out.exists()  # extract wrote nothing it could not finish
    assert not vg.exists()
    assert tree_digest(root) == before
