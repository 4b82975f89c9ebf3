"""Issue 22, item 6: the window opens a folder holding a 3 GiB (sparse) annotation file at
once; that frame opens read-only with the size limit as the reason (it was read whole and
failed with MemoryError), and the file is left as it was."""

from __future__ import annotations

import sys

from fuzz_corpus import SPARSE_SIZE, sparse_huge_folder


def test_huge_annotation_file_opens_read_only_with_the_reason(make_window, tmp_path,
                                                              monkeypatch):
    escaped: list[str] = []
    monkeypatch.setattr(sys, "excepthook",
                        lambda kind, value, tb: escaped.append(f"{kind.__name__}: {value}"))
    folder = sparse_huge_folder(tmp_path)
    window = make_window(folder, autosave=True)
    window.open_image("a.png")
    assert window.current == "a.png"
    assert window.doc.read_only
    assert "larger than the 64 MiB" in window.doc.read_only_reason
    window.open_image("c.png")  # autosave on leaving must not touch the refused file
    assert window.doc.ann is not None and len(window.doc.ann.boxes) == 2
    assert (folder / "a.xml").stat().st_size == SPARSE_SIZE
    assert not escaped, escaped
