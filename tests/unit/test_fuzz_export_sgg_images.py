"""Issue 22, items 5, 8 and 15: ``export vg --sgg --sgg-jpeg`` skips and lists an image that
does not decode (exit 1), as the plain export does, instead of aborting (exit 2); a frame above
Pillow's own pixel limit but within the project's is converted without a
DecompressionBombWarning on stderr."""

from __future__ import annotations

import json

import pytest
from fuzz_corpus import big_png, png_bytes, voc
from fuzz_runner import cli_env, problems, run_cli

pytest.importorskip("h5py")


def _label(folder, stem: str, width: int, height: int) -> None:
    (folder / f"{stem}.xml").write_text(voc(size=(width, height, 3)), encoding="utf-8")


def test_sgg_jpeg_export_skips_and_lists_an_undecodable_image(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    (folder / "a.png").write_bytes(png_bytes())
    (folder / "b.png").write_bytes(png_bytes()[:60])  # header whole, pixels cut off
    (folder / "c.png").write_bytes(png_bytes())
    for stem in "abc":
        _label(folder, stem, 64, 48)
    out = tmp_path / "out"
    res = run_cli("export", ["export", "vg", folder, "--sgg", "--sgg-jpeg", "-o", out],
                  cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 1, res.stdout + res.stderr
    assert "b.png" in res.stdout + res.stderr
    names = [d["file_name"] for d in json.loads((out / "image_data.json").read_text())]
    assert names == ["a.png", "c.png"]
    assert sorted(p.name for p in (out / "images").iterdir()) == ["1.jpg", "2.jpg"]


def test_sgg_jpeg_converts_a_frame_above_pillows_own_pixel_limit(tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    (folder / "big.png").write_bytes(big_png(13400, 13400, mode="1"))
    _label(folder, "big", 13400, 13400)
    res = run_cli("export", ["export", "vg", folder, "--sgg", "--sgg-jpeg", "-o",
                             tmp_path / "out"], cli_env(tmp_path), timeout=60)
    assert not problems(res), problems(res)
    assert res.code == 0
    assert (tmp_path / "out" / "images" / "1.jpg").stat().st_size > 0
