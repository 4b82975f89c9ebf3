"""Two ``suggest --write`` runs at once on one folder: every file a run reports as written holds
that run's relations (the check and the rename are one locked step), and a run that lost a
file says so (``not written``, exit 1), never ``wrote``."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from conftest import make_image

from labelimg_rel.formats.voc import read_voc, write_voc
from labelimg_rel.model import ImageAnnotation

N_FILES, ROUNDS = 80, 2
SPELLINGS = {"a": ["left of", "right of", "above", "below"],
             "b": ["Left_of", "Right_of", "Above", "Below"]}
_WROTE = re.compile(r"^wrote: (.+): \+(\d+) relation")


def _reset(folder) -> None:
    for i in range(N_FILES):
        ann = ImageAnnotation(filename=f"f{i:03d}.png", width=64, height=48)
        for k, label in enumerate(("cup", "bowl", "plate", "spoon")):
            ann.add_box(label, (2 + 15 * k, 2 + 10 * k, 12 + 15 * k, 10 + 10 * k))
        write_voc(ann, folder / f"f{i:03d}.xml")


def test_two_suggest_runs_at_once_never_both_win_a_file(tmp_path):
    folder = tmp_path / "shared"
    for i in range(N_FILES):
        make_image(folder / f"f{i:03d}.png", (64, 48))
    preds = {}
    for run, names in SPELLINGS.items():
        preds[run] = tmp_path / f"preds_{run}.txt"
        preds[run].write_text("\n".join(names) + "\n")
    env = dict(os.environ, LABELIMG_REL_HISTORY_VERSIONS="0")  # the race only, not the history
    lost_to_the_other = 0
    for _round in range(ROUNDS):
        _reset(folder)
        procs = {run: subprocess.Popen(
            [sys.executable, "-m", "labelimg_rel", "suggest", str(folder), "--write",
             "--predicates", str(preds[run])], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            text=True, env=env) for run in SPELLINGS}
        results = {run: p.communicate(timeout=120) for run, p in procs.items()}
        claimed: dict[str, set[str]] = {}
        for run, (out, err) in results.items():
            assert procs[run].returncode in (0, 1), err
            claimed[run] = {m.group(1) for m in map(_WROTE.match, out.splitlines()) if m}
            not_written = [ln for ln in out.splitlines() if ln.startswith("not written:")]
            lost_to_the_other += len(not_written)
            assert (procs[run].returncode == 1) == bool(not_written)
            assert all("not overwritten" in ln for ln in not_written), not_written
        assert not claimed["a"] & claimed["b"]  # never both believe they won
        for run, paths in claimed.items():
            for path in paths:
                predicates = {r.predicate for r in read_voc(path).relations.values()}
                assert predicates <= set(SPELLINGS[run]) and len(predicates) > 0, (run, path)
        # Every file was filled by exactly one of them.
        assert len(claimed["a"] | claimed["b"]) == N_FILES
