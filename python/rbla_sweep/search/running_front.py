"""The running front of a search, the front of everything it has found so far, with its
hypervolume and best values per generation. Each generation's update runs on one worker
thread, in the order the generations arrive, while the next generation is bred and
evaluated (the Rust core and moocore both release the GIL): the figures are those of a
sequential run, the wall time hides them."""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import numpy as np

from ..sweep.tally import nondominated

__all__ = ["RunningFront", "hypervolume"]


def hypervolume(f: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    """Hypervolume of minimised points normalised to [lo, hi] -> [0, 1], reference 1.1."""
    import moocore

    if len(f) == 0:
        return 0.0
    z = (f - lo) / np.where(hi > lo, hi - lo, 1.0)
    z = z[(z < 1.1).all(axis=1)]
    return float(moocore.hypervolume(z, ref=np.full(f.shape[1], 1.1))) if len(z) else 0.0


class RunningFront:
    """The start front's minimised objectives (their range the hypervolume's scale; without
    a start, the first generation's) and each generation's feasible designs, told by
    ``add`` with where each came from (sub-space, generation, core row, ``width`` the
    widest row); ``figures`` waits for every update and gives each one's hypervolume and
    best values, ``found`` the searched designs on the front at the end."""

    def __init__(self, start: np.ndarray, objs: Sequence[tuple[str, str]], width: int) -> None:
        self.objs = list(objs)
        self.front = start
        # where each front point came from: sub-space (-1: the start), generation, core row
        self.sub = np.full(len(start), -1)
        self.gen = np.zeros(len(start), dtype=np.int64)
        self.rows = np.full((len(start), width), np.nan)
        self.lo: np.ndarray | None = None
        self.hi: np.ndarray | None = None
        if len(start):
            self.lo, self.hi = start.min(axis=0), start.max(axis=0)
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rbla-front")
        self._pending: list[Future[dict[str, Any]]] = []

    def add(self, gen: int, parts: list[tuple[int, np.ndarray, np.ndarray]]) -> None:
        """One generation's feasible designs: per sub-space, its index, the designs'
        minimised objectives and their core rows."""
        self._pending.append(self._worker.submit(self._update, gen, parts))

    def _update(self, gen: int, parts: list[tuple[int, np.ndarray, np.ndarray]]) -> dict[str, Any]:
        width = self.rows.shape[1]
        f = [self.front, *(p[1] for p in parts)]
        sub = [self.sub, *(np.full(len(p[1]), p[0]) for p in parts)]
        gens = [self.gen, *(np.full(len(p[1]), gen) for p in parts)]
        rows = [self.rows, *(np.pad(p[2], ((0, 0), (0, width - p[2].shape[1])), constant_values=np.nan) for p in parts)]
        both = np.vstack(f)
        keep = nondominated(both)
        self.front, self.sub, self.gen, self.rows = both[keep], np.concatenate(sub)[keep], np.concatenate(gens)[keep], np.vstack(rows)[keep]
        if self.lo is None and len(self.front):
            self.lo, self.hi = self.front.min(axis=0), self.front.max(axis=0)
        best = {f"best_{c}": (float(-col.min() if s == "max" else col.min()) if len(col) else None)
                for (c, s), col in zip(self.objs, self.front.T)}
        hv = hypervolume(self.front, self.lo, self.hi) if self.lo is not None and self.hi is not None else 0.0
        return {"hypervolume": hv, **best}

    def figures(self) -> list[dict[str, Any]]:
        return [p.result() for p in self._pending]

    def found(self) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """The searched designs on the front once every update is done: per sub-space, its
        index, their generations and their core rows (NaN-padded to the widest sub-space)."""
        self.figures()
        return [(int(i), self.gen[self.sub == i], self.rows[self.sub == i]) for i in np.unique(self.sub[self.sub >= 0])]

    def close(self) -> None:
        self._worker.shutdown(wait=True, cancel_futures=True)
