"""Issue 22, item 17: opening a folder in the window removes our own stale temp files from its
image folder (older than a minute, our naming only), before anything is saved."""

from __future__ import annotations

from fuzz_corpus import png_bytes, stale_temps, voc


def test_opening_a_folder_sweeps_our_stale_temp_files(make_window, tmp_path):
    folder = tmp_path / "frames"
    folder.mkdir()
    (folder / "a.png").write_bytes(png_bytes())
    (folder / "a.xml").write_text(voc(), encoding="utf-8")
    temps = stale_temps(folder)
    window = make_window(folder, autosave=False)
    assert window.current == "a.png"
    assert not temps["stale"].exists()
    assert temps["young"].exists() and temps["foreign"].exists()
