"""Item 1 of issue 22: the window opens an image folder whose name is not valid UTF-8 (it
crashed in the per-folder settings with UnicodeEncodeError), lists its image and remembers
the folder's record."""

from __future__ import annotations

import os
import sys

import pytest
from fuzz_corpus import non_utf8_folder


@pytest.mark.skipif(sys.platform == "darwin", reason="macOS refuses non-UTF-8 file names")
def test_window_opens_a_folder_with_a_non_utf8_name(make_window, tmp_path, monkeypatch):
    escaped: list[str] = []
    monkeypatch.setattr(sys, "excepthook",
                        lambda kind, value, tb: escaped.append(f"{kind.__name__}: {value}"))
    folder = os.fsdecode(non_utf8_folder(tmp_path))
    window = make_window(folder)
    assert window.dataset is not None and window.dataset.images == ["caf\udce9.png"]
    window.open_image(window.dataset.images[0])
    window.prefs.remember_folder(folder, save_dir=folder)
    assert window.prefs.folder(folder).image_dir == os.path.abspath(folder)
    assert not escaped, escaped


@pytest.mark.skipif(sys.platform == "darwin", reason="macOS refuses non-UTF-8 file names")
def test_an_image_with_a_non_utf8_name_shows_its_pixels(make_window, tmp_path, qtbot):
    from labelimg_rel.gui.image_loader import header_size

    folder = os.fsdecode(non_utf8_folder(tmp_path))
    name = "caf\udce9.png"
    assert header_size(os.path.join(folder, name)).isValid()  # Qt alone took it as no file
    window = make_window(folder)
    window.open_image(name)
    qtbot.waitUntil(lambda: window.loader.cached(name) is not None, timeout=10_000)
    assert not window.loader.cached(name).isNull()
    assert len(window.doc.ann.boxes) == 2
