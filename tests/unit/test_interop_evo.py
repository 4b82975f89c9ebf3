"""Trajectories written by evo (the robotics trajectory tool) load as evo means them: its TUM
writer is numpy.savetxt's '%.18e', so every stamp is scientific notation and must still become
the exact nanoseconds written, not a float's rounding of them."""

import numpy as np
import pytest

from labelimg_rel.cli import main
from labelimg_rel.formats.poses import load_poses
from tests.conftest import make_image


@pytest.fixture
def evo(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("HOME", str(tmp_path_factory.mktemp("home")))  # evo keeps settings there
    pytest.importorskip("evo", reason="evo is in the [interop] extra")
    from evo.core.trajectory import PoseTrajectory3D
    from evo.tools import file_interface

    return PoseTrajectory3D, file_interface


def _trajectory(evo, n: int = 500):
    traj_cls, _fi = evo
    stamps = 1_650_000_000.0 + np.arange(n) * 0.01 + 0.0031  # 100 Hz, off the round seconds
    rng = np.random.default_rng(7)
    xyz = np.cumsum(rng.normal(scale=0.01, size=(n, 3)), axis=0)
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (n, 1))
    return traj_cls(positions_xyz=xyz, orientations_quat_wxyz=quat, timestamps=stamps)


def test_an_evo_tum_file_loads_exactly(evo, tmp_path):
    _cls, file_interface = evo
    path = tmp_path / "traj.tum"
    file_interface.write_tum_trajectory_file(str(path), _trajectory(evo))
    first = path.read_text().splitlines()[0].split()[0]
    assert "e+09" in first  # what evo really writes
    track = load_poses(path)
    back = file_interface.read_tum_trajectory_file(str(path))  # evo's own reading
    assert track.layout == "tum" and len(track) == len(back.timestamps) == 500
    assert np.array_equal(track.xyz, back.positions_xyz)  # bit for bit
    # The nanoseconds are the decimal digits evo wrote, exactly (a float has ~240 ns steps).
    texts = [line.split()[0] for line in path.read_text().splitlines()]
    from decimal import Decimal

    want = [int(Decimal(t) * 10**9) for t in texts]
    assert track.stamps_ns.tolist() == want
    assert np.abs(track.stamps_ns / 1e9 - back.timestamps).max() < 1e-6


def test_images_sync_to_an_evo_trajectory(evo, tmp_path, capsys):
    _cls, file_interface = evo
    path = tmp_path / "traj.tum"
    file_interface.write_tum_trajectory_file(str(path), _trajectory(evo))
    for k in range(5):  # frames at 5 Hz, named by their ns stamps
        make_image(tmp_path / "img" / f"{1_650_000_000_000_000_000 + k * 200_000_000}.png",
                   (32, 24))
    assert main(["poses", "check", str(tmp_path / "img"), str(path)]) == 0
    out = capsys.readouterr().out
    assert "5 images: 5 matched, 0 unmatched" in out and "median 3.10" in out
