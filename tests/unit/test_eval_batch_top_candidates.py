"""The batched scoring's shortcuts give what the plain ways give: each frame's 100 best (pair,
predicate) candidates taken by partition are the stable sort's first 100, in its order (ties,
at the cut too, padding as inf, rows shorter than 100); labelled triples found by a sorted
search of coded predictions get the ranks the per-predicate lookup gives."""

import numpy as np
import pytest

from labelimg_rel.sgg_eval_batch import _top_stable


@pytest.mark.parametrize("seed", range(8))
def test_the_top_candidates_are_the_stable_sorts_first_k(seed):
    rng = np.random.default_rng(seed)
    for n, k in ((500, 100), (101, 100), (100, 100), (40, 100), (7, 3)):
        keys = -rng.choice([0.1, 0.2, 0.25, 0.5], size=(30, n)) * rng.choice([1.0, 0.5],
                                                                           size=(30, n))
        keys[rng.random((30, n)) < 0.3] = np.inf  # padded candidates sort last
        keys[:3] = np.inf  # a frame with nothing real
        keys[3:15] = -rng.random((12, n))  # no ties: the partition path
        keys[14, rng.random(n) < 0.5] = np.inf
        want = np.argsort(keys, axis=1, kind="stable")[:, :k]
        assert np.array_equal(_top_stable(keys, k), want), (n, k)


def random_matches(rng, n_b=40, n_gt=6, n_m=9, n_g=8, n_k=30, n_p=4, unique=True):
    stands = rng.integers(-1, n_gt, size=(n_b, n_m))  # each predicted box: one labelled or none
    ok_box = np.zeros((n_b, n_gt, n_m), dtype=bool)
    b, m = np.nonzero(stands >= 0)
    ok_box[b, stands[b, m], m] = True
    if not unique:
        ok_box[0, :2, 0] = True  # one predicted box stands for two labelled ones
    rels = np.stack([rng.integers(0, n_gt, (n_b, n_g)), rng.integers(0, n_gt, (n_b, n_g)),
                     rng.integers(0, n_p + 1, (n_b, n_g))], axis=2)  # n_p: labelled only
    ps, po = rng.integers(0, n_m, (n_b, n_k)), rng.integers(0, n_m, (n_b, n_k))
    predicate = rng.integers(0, n_p, (n_b, n_k))
    valid = rng.random((n_b, n_k)) < 0.9
    return ok_box, rels, ps, po, predicate, valid


@pytest.mark.parametrize("seed", range(6))
def test_labelled_triples_find_their_first_rank_by_code_as_by_predicate(seed):
    """Ranked predictions coded (frame, subject, object, predicate) find each labelled
    triple's first rank as the per-predicate lookup does, repeated predictions and
    duplicates included; a predicted box standing for two labelled boxes takes the lookup."""
    from labelimg_rel.sgg_eval_batch import _first_match_by_code, _first_match_by_predicate

    rng = np.random.default_rng(seed)
    args = random_matches(rng)
    want = _first_match_by_predicate(*args)
    assert np.array_equal(_first_match_by_code(*args), want)
    assert (want != np.iinfo(np.int64).max).any()  # some are found
    assert _first_match_by_code(*random_matches(rng, unique=False)) is None
