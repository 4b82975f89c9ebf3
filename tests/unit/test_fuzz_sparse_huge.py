"""Issue 22, items 6 and 9: a 3 GiB sparse annotation file is refused at once (over the
documented size limit) by every command, instead of being read into memory for a minute."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from fuzz_corpus import SPARSE_SIZE, sparse_huge_folder, tree_digest
from fuzz_runner import cli_env, problems, run_cli

from labelimg_rel.dataset import load_annotation
from labelimg_rel.errors import AnnotationFileError
from labelimg_rel.limits import MAX_ANNOTATION_BYTES

COMMANDS = {"check": ["check"], "check-geometry": ["check", "--geometry", "--json"],
            "stats": ["stats"], "suggest-write": ["suggest", "--write"],
            "propagate": ["propagate"], "export": ["export", "vg"],
            "convert": ["convert", "--to", "createml-rel"]}


def _digest(folder: Path) -> dict[str, object]:
    """The small files' hashes and the sparse ones' size and mtime (hashing 6 GiB of zeros
    would take the test's whole time budget)."""
    sparse = sorted(p for p in folder.iterdir() if p.stat().st_size >= SPARSE_SIZE)
    return {**tree_digest(folder, tuple(sparse)),
            **{p.name: (p.stat().st_size, p.stat().st_mtime_ns) for p in sparse}}


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_huge_sparse_annotation_files_are_refused_at_once(tmp_path, name):
    folder = sparse_huge_folder(tmp_path)
    before = _digest(folder)
    argv: list[object] = [COMMANDS[name][0], folder, *COMMANDS[name][1:]]
    if name in ("export", "convert"):
        argv = [*COMMANDS[name][:2], folder] if name == "export" else argv
        argv += ["-o", tmp_path / "out"]
    res = run_cli(name, argv, cli_env(tmp_path), timeout=20)
    assert not problems(res), problems(res)
    assert res.seconds < 20
    said = res.stdout + res.stderr
    assert "is 3.0 GiB, larger than the 64 MiB" in said and "a.xml" in said, said
    after = _digest(folder)
    if name == "suggest-write":  # the one readable file is filled in, as it should be
        before.pop("c.xml"), after.pop("c.xml")
        after = {k: v for k, v in after.items()  # and its write lock and history
                 if not k.startswith(".labelimg-rel" + os.sep)}
    assert after == before


def test_reader_refuses_a_file_over_the_limit_before_reading(tmp_path):
    path = tmp_path / "big.xml"
    with open(path, "wb") as fh:
        fh.truncate(MAX_ANNOTATION_BYTES + 1)
    with pytest.raises(AnnotationFileError, match="larger than the 64 MiB"):
        load_annotation(str(path), [])
