"""Issue 22, items 2, 3 and 11: the scale the tool promises (labelimg_rel/limits.py). 300 boxes
get all 89,700 suggestions; beyond MAX_PAIRWISE_BOXES a frame is refused in one line by every
command that works on all pairs; ``check --geometry`` on 10,000 boxes needs no N x N matrix.
The children run under a 3 GiB address-space limit, so an unbounded allocation fails here
instead of swapping the machine. Each case stays a few seconds on a loaded machine (one case
per command; the 89,700 relations written once, then checked in the XML and read back in
separate cases)."""

from __future__ import annotations

import io
import resource
from contextlib import redirect_stdout

import numpy as np
import pytest
from fuzz_corpus import crowded_folder, tree_digest
from fuzz_runner import cli_env, problems, run_cli

from labelimg_rel.cli import main
from labelimg_rel.dataset import load_annotation
from labelimg_rel.formats.common import read_file_bytes
from labelimg_rel.formats.voc import parse_xml_bytes
from labelimg_rel.limits import MAX_PAIRWISE_BOXES, PROMISED_BOXES
from labelimg_rel.spatial import ABOVE, BELOW, LEFT, RIGHT, pair_predicates, point_predicate_matrix

LIMIT_AS = 3 * 1024**3


def _bounded() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT_AS, LIMIT_AS))


def _old_rule(c: np.ndarray) -> np.ndarray:
    """The rule as the string-matrix code wrote it (reference for the byte-code version)."""
    dx = c[:, None, 0] - c[None, :, 0]
    dy = c[:, None, 1] - c[None, :, 1]
    out = np.where(np.abs(dx) >= np.abs(dy), np.where(dx < 0, LEFT, RIGHT),
                   np.where(dy < 0, ABOVE, BELOW)).astype(object)
    out[(dx == 0) & (dy == 0)] = ""
    return out


def test_predicate_matrix_keeps_its_answers_in_bytes_per_pair():
    rng = np.random.default_rng(7)
    c = np.round(rng.uniform(0, 50, size=(700, 2)))  # rounded: many ties and diagonals
    assert (point_predicate_matrix(c) == _old_rule(c)).all()
    s, o = rng.integers(0, 700, 500), rng.integers(0, 700, 500)
    assert pair_predicates(c, s.tolist(), o.tolist()) == _old_rule(c)[s, o].tolist()


def test_check_geometry_on_ten_thousand_boxes_stays_in_memory(tmp_path):
    folder = crowded_folder(tmp_path, 10_000, rels=200)
    res = run_cli("check-geometry", ["check", folder, "--geometry"], cli_env(tmp_path),
                  timeout=60, preexec=_bounded)
    assert not problems(res), problems(res) + [res.stderr[-500:]]
    assert res.code == 1 and "geometry:" in res.stdout


PAIRS = PROMISED_BOXES * (PROMISED_BOXES - 1)


@pytest.fixture(scope="module")
def every_pair(tmp_path_factory) -> tuple[str, str]:
    """The promised 300 boxes with every suggestion written (once for the two cases below:
    writing and reading back 89,700 relations in one case took over 10 s at load 12)."""
    folder = crowded_folder(tmp_path_factory.mktemp("promised"), PROMISED_BOXES)
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["suggest", str(folder), "--write"]) == 0
    return str(folder / "f.xml"), out.getvalue()


def test_suggest_writes_every_pair_of_the_promised_three_hundred_boxes(every_pair):
    path, said = every_pair
    assert f"added {PAIRS} relation(s) to 1 file(s)" in said
    root = parse_xml_bytes(read_file_bytes(path), path)  # the reader's own parser
    ids = {int(o.findtext("id")) for o in root.iter("object")}
    ends = [(int(r.findtext("subject_id")), int(r.findtext("object_id")))
            for r in root.iter("relation")]
    assert len(ids) == PROMISED_BOXES and len(ends) == PAIRS
    assert set(ends) == {(s, o) for s in ids for o in ids if s != o}


def test_the_promised_frame_with_every_pair_reads_back_whole(every_pair):
    path, _said = every_pair
    assert len(load_annotation(path, []).relations) == PAIRS


@pytest.mark.parametrize("command", ["suggest", "propagate"])
def test_suggest_and_propagate_refuse_a_frame_over_the_limit_in_one_line(tmp_path, command):
    folder = crowded_folder(tmp_path, 3_000)
    (folder / "g.png").write_bytes((folder / "f.png").read_bytes())  # propagate's target
    before = tree_digest(folder)
    argv = {"suggest": ["suggest", folder, "--write"], "propagate": ["propagate", folder]}
    res = run_cli(command, argv[command], cli_env(tmp_path), timeout=60, preexec=_bounded)
    assert not problems(res), problems(res)
    assert res.code == 1, res.stdout + res.stderr
    said = [ln for ln in res.stdout.splitlines() if f"more than the {MAX_PAIRWISE_BOXES}" in ln]
    assert len(said) == 1 and "3,000 boxes" in said[0], res.stdout
    assert tree_digest(folder) == before
