"""A writer failing mid-way leaves the previous file byte-identical and no temp files behind."""

import os

import pytest

from labelimg_rel import atomic
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.formats.reference import write_reference
from labelimg_rel.formats.voc import write_voc


def _writers():
    return [("a.xml", lambda ann, p: write_voc(ann, p)),
            ("a.json", lambda ann, p: write_reference([ann], p))]


@pytest.mark.parametrize("name,write", _writers())
def test_failing_replace_keeps_old_file(tmp_path, monkeypatch, two_cups, name, write):
    path = tmp_path / name
    write(two_cups, path)
    before = path.read_bytes()
    two_cups.remove_box(1)

    def boom(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(atomic.os, "replace", boom)
    with pytest.raises(AnnotationFileError, match="No space left"):
        write(two_cups, path)
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == [name]


def test_failing_write_keeps_old_file(tmp_path, monkeypatch, two_cups):
    path = tmp_path / "a.xml"
    write_voc(two_cups, path)
    before = path.read_bytes()
    real_fdopen = os.fdopen

    class Half:
        def __init__(self, fh):
            self.fh = fh

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

        def write(self, data):
            self.fh.write(data[: len(data) // 2])
            raise KeyboardInterrupt  # a kill arriving mid-write

        def flush(self):
            self.fh.flush()

        def fileno(self):
            return self.fh.fileno()

    monkeypatch.setattr(atomic.os, "fdopen", lambda fd, mode: Half(real_fdopen(fd, mode)))
    with pytest.raises(KeyboardInterrupt):
        write_voc(two_cups, path)
    assert path.read_bytes() == before
    assert os.listdir(tmp_path) == ["a.xml"]
