"""A save killed before or after its rename never loses the version it replaces: the file is
whole (old or new), and the old version is in the history, fsynced before the rename made the
history its only copy. The new version's own history copy is fsynced off the save's critical
path (a worker thread), so the save waits for one file fsync and one folder fsync."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap

import pytest
from conftest import make_image
from fuzz_corpus import voc
from fuzz_runner import cli_env

from labelimg_rel.history import versions

# argv: folder, where the save is killed ("replace": just before its rename, "renamed": just
# after it, before the folder's fsync), the number of saves before the killed one, the
# label's word. Logs each fsync'd
# path and each rename to folder/log.txt, flushed, so the test sees their order.
SAVER = textwrap.dedent("""
    import os, signal, sys
    from labelimg_rel.dataset import Dataset
    folder, kill_at, before, word = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
    log = open(os.path.join(folder, "log.txt"), "a", buffering=1)
    real_fsync, real_replace = os.fsync, os.replace
    armed = [False]
    def fsync(fd):
        real_fsync(fd)
        path = os.readlink(f"/proc/self/fd/{fd}")
        log.write(f"fsync {path}\\n")
    def replace(src, dst):
        if armed[0] and kill_at == "replace" and dst.endswith("a.xml"):
            log.write("killed before the rename\\n")
            os.kill(os.getpid(), signal.SIGKILL)
        real_replace(src, dst)
        log.write(f"rename {dst}\\n")
        if armed[0] and kill_at == "renamed" and dst.endswith("a.xml"):
            os.kill(os.getpid(), signal.SIGKILL)
    os.fsync, os.replace = fsync, replace
    ds = Dataset(folder)
    ann, _ = ds.load("a.png")
    for k in range(before + 1):
        armed[0] = k == before
        ann.boxes[1].label = f"{word} {k}"
        ds.save("a.png", ann)
    """)


def _run(folder, kill_at: str, before: int, tmp_path, word: str = "label") -> int:
    proc = subprocess.run([sys.executable, "-c", SAVER, str(folder), kill_at, str(before), word],
                          env=cli_env(tmp_path), capture_output=True, timeout=60,
                          stdin=subprocess.DEVNULL)
    return proc.returncode


@pytest.fixture
def folder(tmp_path):
    d = tmp_path / "frames"
    d.mkdir()
    make_image(d / "a.png", (64, 48))
    (d / "a.xml").write_text(voc([(1, "from labelimg", 2, 2, 20, 20)], []), encoding="utf-8")
    return d


def _labels_kept(path) -> list[str]:
    out = []
    for v in versions(str(path)):
        with open(v.path, encoding="utf-8") as fh:
            text = fh.read()
        out.append(text.split("<name>")[1].split("</name>")[0])
    return out


def _order(folder) -> list[str]:
    return (folder / "log.txt").read_text().splitlines()


@pytest.mark.parametrize("kill_at", ["replace", "renamed"])
def test_a_save_killed_at_its_rename_keeps_an_outside_version(folder, tmp_path, kill_at):
    """The file another tool wrote is kept (and fsynced) before it is replaced."""
    before = (folder / "a.xml").read_bytes()
    assert _run(folder, kill_at, 0, tmp_path) == -signal.SIGKILL
    now = (folder / "a.xml").read_bytes()
    assert now == before if kill_at == "replace" else b"<name>label 0</name>" in now
    assert "from labelimg" in _labels_kept(folder / "a.xml")
    log = _order(folder)
    kept = next(k for k, line in enumerate(log) if "/history/a/" in line)
    assert log[kept].startswith("fsync ")
    assert not any(line.startswith("rename ") for line in log[:kept])


@pytest.mark.parametrize("kill_at", ["replace", "renamed"])
def test_a_killed_second_save_finds_the_first_saves_version_on_disk(folder, tmp_path, kill_at):
    """Saved once, then killed at the next save's rename: the first save's version, which the
    next save does not copy again, was fsynced before that rename."""
    assert _run(folder, kill_at, 1, tmp_path) == -signal.SIGKILL
    kept = _labels_kept(folder / "a.xml")
    assert "label 0" in kept and "from labelimg" in kept
    log = _order(folder)
    first = next(v.path for v in versions(str(folder / "a.xml"))
                 if "label 0" in open(v.path, encoding="utf-8").read())
    renames = [k for k, line in enumerate(log) if line == f"rename {folder / 'a.xml'}"]
    synced = log.index(f"fsync {os.path.realpath(first)}")
    # the first rename is the first save's; the version it recorded was on disk before the
    # second save's rename (or before its kill, which stood in for that rename)
    end = renames[1] if len(renames) > 1 else len(log)
    assert synced < end
    if kill_at == "renamed":
        assert b"<name>label 1</name>" in (folder / "a.xml").read_bytes()


def test_a_second_process_relies_on_the_first_ones_version_only_once_synced(folder, tmp_path):
    """A version another process recorded moments ago is fsynced by the next writer before
    its rename (its own worker may not have run yet)."""
    assert _run(folder, "none", 0, tmp_path) == 0
    (folder / "log.txt").unlink()
    assert _run(folder, "replace", 0, tmp_path, "second") == -signal.SIGKILL
    newest = versions(str(folder / "a.xml"))[0]
    log = _order(folder)
    assert f"fsync {os.path.realpath(newest.path)}" in log
    assert log.index(f"fsync {os.path.realpath(newest.path)}") < \
        log.index("killed before the rename")


def test_the_rename_is_made_durable_before_the_process_ends(folder, tmp_path):
    """The folder's fsync runs on the worker after the save returned, and a process that
    ends normally ends after it."""
    assert _run(folder, "none", 0, tmp_path) == 0
    log = _order(folder)
    renamed = log.index(f"rename {folder / 'a.xml'}")
    assert f"fsync {os.path.realpath(folder)}" in log[renamed + 1:]
