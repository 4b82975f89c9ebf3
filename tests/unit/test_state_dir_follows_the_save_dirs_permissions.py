"""In a save dir teammates share through a group (group-writable), the write lock and the
history are group-writable too, so a teammate's save can take the lock and keep its versions."""

from __future__ import annotations

import os
import stat

from conftest import make_image

from labelimg_rel.dataset import Dataset
from labelimg_rel.history import history_root, versions


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_lock_and_history_are_as_writable_for_the_group_as_the_save_dir(tmp_path):
    images, labels = tmp_path / "img", tmp_path / "labels"
    make_image(images / "a.png", (64, 48))
    labels.mkdir()
    os.chmod(labels, 0o2775)  # a shared folder: group-writable, new files keep its group
    old_umask = os.umask(0o022)
    try:
        dataset = Dataset(images, labels)
        dataset.save("a.png", dataset.new_annotation("a.png"))
    finally:
        os.umask(old_umask)
    state = labels / ".labelimg-rel"
    assert _mode(state) == 0o2775
    assert _mode(state / "lock") & 0o060 == 0o060
    root = history_root(str(labels))
    assert _mode(root) == 0o2775 and _mode(os.path.join(root, "a")) == 0o2775
    assert len(versions(str(labels / "a.xml"))) == 1
