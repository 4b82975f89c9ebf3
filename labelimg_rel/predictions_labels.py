"""The folder's labels read for scoring a model, beside the reading of its predictions.

Both are big (10,000 VOC files; a 70 MB prediction file) and independent, so a worker process
reads the labels while this process parses the predictions. Whatever chunk the worker has not
started when its result is wanted is read here instead (its future cancelled), so no core
idles while the worker starts (spawn imports the package afresh); without a worker process
everything is read here, with the same results in the same order.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from .dataset import Dataset
from .dataset_workers import Loaded, init_worker_process, worker_initargs
from .eval_labels import load_eval_batch

WORKER_MIN = 2000  # fewer files: starting a process costs more than it saves
CHUNK = 250


def _idle_core() -> bool:
    """A core is free for the worker: on a machine already busy, a second process only adds
    its start-up (the results are the same either way)."""
    cores = os.cpu_count() or 1
    return cores > 1 and os.getloadavg()[0] < cores - 0.5


class LabelReads:
    """Start reading ``dataset``'s labels (as ``EvalRecord``, see ``eval_labels``) now;
    ``results()`` yields them."""

    def __init__(self, dataset: Dataset, worker: bool | None = None) -> None:
        self.dataset = dataset
        names = list(dataset.images)
        self.chunks = [names[s:s + CHUNK] for s in range(0, len(names), CHUNK)]
        self.pool: ProcessPoolExecutor | None = None
        self.futures: list[Future[list[Loaded]]] = []
        if worker is None:
            worker = len(names) >= WORKER_MIN and _idle_core()
        if not worker:
            return
        try:
            self.pool = ProcessPoolExecutor(
                max_workers=1, mp_context=multiprocessing.get_context("spawn"),
                initializer=init_worker_process, initargs=worker_initargs(dataset, None))
            self.futures = [self.pool.submit(load_eval_batch, chunk) for chunk in self.chunks]
        except (OSError, BrokenProcessPool):
            self.close()

    def _here(self, chunk: list[str]) -> list[Loaded]:
        return load_eval_batch(chunk, self.dataset)

    def close(self) -> None:
        """Stop the worker (what it has not started is never read)."""
        if self.pool is not None:
            self.pool.shutdown(wait=False, cancel_futures=True)
        self.pool, self.futures = None, []

    def results(self) -> Iterator[Loaded]:
        """(record or None, error or None, notes) per image, in the folder's order."""
        stolen: dict[int, list[Loaded]] = {}
        back = len(self.chunks)  # futures[back:] were taken over here or started
        try:
            for i, chunk in enumerate(self.chunks):
                if i in stolen:
                    yield from stolen.pop(i)
                    continue
                if not self.futures:
                    yield from self._here(chunk)
                    continue
                future = self.futures[i]
                while back > i + 1 and not future.done():
                    back -= 1
                    if not self.futures[back].cancel():
                        back = i + 1  # started: so is every chunk before it
                        break
                    stolen[back] = self._here(self.chunks[back])
                try:
                    yield from future.result()
                except BrokenProcessPool:  # the worker died: the rest is read here
                    self.close()
                    yield from self._here(chunk)
        finally:
            self.close()
