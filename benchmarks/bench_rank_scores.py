"""The ranking's per-frame scoring, one frame at a time against all frames at once.

python benchmarks/bench_rank_scores.py [--frames 10000] [--rels 100]

Synthetic frames shaped like the ranking's in bench_eval (four labelled boxes, 12 labelled
relations; 20 predicted boxes and R predicted relations with SGB's full 50-predicate score
vectors). Prints one JSON line: CPU seconds of each way, whether their counts agree at a few
thresholds, and the load average.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import time

import numpy as np

from labelimg_rel.predictions import FramePrediction
from labelimg_rel.predictions_rank_batch import RankedFrame, scores_batch
from labelimg_rel.predictions_rank_scores import RankScores, frame_scores

LABELS = ["red container", "orange container", "yellow container", "robot manipulator"]
ORDER = [f"p{i}" for i in range(50)]


def frame(rng: random.Random, name: str, n_rels: int) -> RankedFrame:
    rects = np.array([[100 + 300 * i, 200, 300 + 300 * i, 400] for i in range(4)], float)
    rels = [(s, rng.choice(ORDER), o) for s in range(4) for o in range(4) if s != o]
    boxes = np.array([rects[i % 4] + rng.choice([0, 5, 120]) for i in range(20)])
    labels = [LABELS[i % 4] for i in range(20)]
    pairs = np.array([rng.sample(range(20), 2) for _ in range(n_rels)], dtype=np.int64)
    vec = np.array([[rng.random() for _ in ORDER] for _ in range(n_rels)])
    best = vec.argmax(1)
    pred = FramePrediction(name, boxes, labels, np.array([rng.random() for _ in range(20)]),
                           pairs, [ORDER[b] for b in best], vec.max(1), vec)
    return RankedFrame(name, LABELS, rects, rels, pred)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=10000)
    ap.add_argument("--rels", type=int, default=100)
    args = ap.parse_args()
    rng = random.Random(0)
    frames = [frame(rng, f"{i:05d}.jpg", args.rels) for i in range(args.frames)]
    t = time.process_time()
    one = RankScores.of([(f.name, frame_scores(f.labels, f.rects, f.rels, f.frame, ORDER))
                         for f in frames])
    one_s = time.process_time() - t
    t = time.process_time()
    batch = scores_batch(frames, ORDER)
    batch_s = time.process_time() - t
    same = all(one.counts(b, r) == batch.counts(b, r) for b in (0.0, 0.5, 0.9)
               for r in (0.0, 0.3, 0.9))
    print(json.dumps({"frames": args.frames, "rels": args.rels, "one_by_one_cpu_s":
                      round(one_s, 3), "batched_cpu_s": round(batch_s, 3), "same_counts": same,
                      "load_average": os.getloadavg()[0]}))


if __name__ == "__main__":
    main()
