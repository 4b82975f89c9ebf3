"""Issue 22, items 5 and 12: ``propagate`` skips and lists a frame it cannot fill (a bomb, an
image that does not decode under --refine) and goes on (exit 1), so a re-run is not stopped at
the same image; --refine names the file; a frame over Pillow's own pixel limit but within the
project's is followed, not refused."""

from __future__ import annotations

from fuzz_corpus import big_jpeg, bomb_png, png_bytes, sequence_folder, truncated_jpeg
from fuzz_runner import cli_env, problems, run_cli


def _frames() -> dict[str, bytes]:
    return {"f1.png": png_bytes(), "f2.png": bomb_png(), "f3.jpg": truncated_jpeg(),
            "f4.png": png_bytes()}


def test_propagate_skips_and_lists_a_bomb_frame_and_fills_the_rest(tmp_path):
    folder = sequence_folder(tmp_path, _frames())
    res = run_cli("propagate", ["propagate", folder], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 1, res.stdout + res.stderr
    assert "f2.png" in res.stdout and "decompression bomb" in res.stdout
    assert {p.name for p in folder.glob("*.xml")} == {"f0.xml", "f1.xml", "f3.xml", "f4.xml"}
    again = run_cli("propagate", ["propagate", folder], cli_env(tmp_path))
    assert again.code == 1 and "filled 0 frame(s)" in again.stdout
    assert "f2.png" in again.stdout  # listed again, nothing else refused


def test_propagate_refine_names_the_truncated_image(tmp_path):
    folder = sequence_folder(tmp_path, _frames())
    res = run_cli("propagate", ["propagate", folder, "--refine"], cli_env(tmp_path))
    assert not problems(res), problems(res)
    assert res.code == 1
    lines = [ln for ln in res.stdout.splitlines() if "truncated" in ln]
    assert lines and all("f3.jpg" in ln for ln in lines), res.stdout
    assert (folder / "f4.xml").exists()  # the frame after the bad one is filled


def test_propagate_refine_follows_a_frame_above_pillows_pixel_limit(tmp_path):
    folder = tmp_path / "big"
    folder.mkdir()
    frame = big_jpeg(13400, 13400)  # decoded DCT-scaled: cheap, yet over Pillow's limit
    (folder / "f0.jpg").write_bytes(frame)
    (folder / "f0.xml").write_text(
        '<annotation verified="yes"><filename>f0.jpg</filename><size><width>13400</width>'
        "<height>13400</height><depth>1</depth></size><object><id>1</id><name>cup</name>"
        "<bndbox><xmin>100</xmin><ymin>100</ymin><xmax>900</xmax><ymax>900</ymax></bndbox>"
        "</object></annotation>", encoding="utf-8")
    (folder / "f1.jpg").write_bytes(frame)
    res = run_cli("propagate", ["propagate", folder, "--refine"], cli_env(tmp_path),
                  timeout=60)
    assert not problems(res), problems(res)
    assert "filled 1 frame(s)" in res.stdout, res.stdout + res.stderr
