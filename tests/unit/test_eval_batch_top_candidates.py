"""The batched scoring takes each frame's 100 best (pair, predicate) candidates by partition
instead of sorting whole rows: the columns must be the stable sort's first 100, in its order,
with ties (at the cut too), padding (inf) and rows shorter than 100."""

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
