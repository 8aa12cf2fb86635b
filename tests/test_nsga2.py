"""NSGA-II's generation in the Rust core (rbla_core::pareto, rbla_core::nsga2) held to
references: the fronts to moocore's, the survival to the numpy implementation it replaced,
the variation to pymoo's own operators (in distribution: the random streams differ)."""

from __future__ import annotations

import numpy as np
import pytest

import rbla_sweep as rs

core = rs._core


def _ties(rng: np.random.Generator, n: int, k: int) -> np.ndarray:
    """Points with many ties and identical rows, −0 beside 0."""
    f = rng.integers(-3, 4, size=(n, k)).astype(float) * rng.choice([1.0, 0.5, 1e-3], size=(n, k))
    f[rng.random((n, k)) < 0.05] = -0.0
    return f


@pytest.mark.parametrize("seed", range(8))
def test_the_fronts_are_moocores(seed):
    import moocore

    rng = np.random.default_rng(seed)
    k = 1 + seed % 4
    for f in (_ties(rng, 1500, k), rng.random((3000, k))):
        want = moocore.pareto_rank(f)
        np.testing.assert_array_equal(core.fronts(f), want)
        np.testing.assert_array_equal(core.fronts(f, 3), np.where(want < 3, want, -1))
        np.testing.assert_array_equal(core.fronts(f, 1) == 0, moocore.is_nondominated(f, keep_weakly=True))


def test_bad_points_are_named():
    with pytest.raises(rs.ArgumentError, match="f: row 1 holds NaN"):
        core.fronts(np.array([[0.0, 1.0], [np.nan, 0.0]]))
    with pytest.raises(rs.ArgumentError, match="cv"):
        core.nsga2_survive(np.zeros((3, 2)), np.zeros(2), 2)
    with pytest.raises(rs.ArgumentError, match="unit cube"):
        core.nsga2_offspring(np.full((2, 2), 1.5), np.zeros(2, dtype=np.int64), np.zeros(2), 4, 0)


def _survive_reference(f: np.ndarray, cv: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The survival as numpy and moocore did it before it moved to Rust: feasible designs by
    front and crowding distance, then the infeasible by violation, ties in order."""
    import moocore

    n = len(f)
    rank = np.empty(n, dtype=np.int64)
    crowd = np.zeros(n)
    ok = cv <= 0
    if ok.any():
        rank[ok] = moocore.pareto_rank(f[ok])
        crowd[ok] = core.crowding(np.ascontiguousarray(f[ok]), rank[ok].astype(np.int64))
    top = rank[ok].max() + 1 if ok.any() else 0
    bad = np.flatnonzero(~ok)
    rank[bad[np.argsort(cv[bad], kind="stable")]] = top + np.arange(len(bad))
    keep = np.lexsort((-crowd, rank))[:size]
    return keep, rank[keep], crowd[keep]


@pytest.mark.parametrize("seed", range(6))
def test_the_survivors_are_the_numpy_references(seed):
    rng = np.random.default_rng(seed)
    n, k = 800, 1 + seed % 3
    f = _ties(rng, n, k) if seed % 2 else rng.random((n, k))
    cv = np.where(rng.random(n) < [0.1, 0.5, 0.95][seed % 3], 0.0, rng.integers(1, 20, n) * 0.5)
    for size in (1, 50, 400, 799, 800, 1000):
        keep, rank, crowd = core.nsga2_survive(f, cv, size)
        want = _survive_reference(f, cv, size)
        np.testing.assert_array_equal(keep, want[0])
        np.testing.assert_array_equal(rank, want[1])
        np.testing.assert_array_equal(crowd, want[2])


def _offspring_pymoo(x, rank, crowd, n, rng):
    """The variation with pymoo's own SBX and PM functions (the numpy implementation the
    core's replaced): binary tournaments, crossover 0.9, exchange 0.5, mutation 0.9."""
    from pymoo.operators.crossover.sbx import cross_sbx
    from pymoo.operators.mutation.pm import mut_pm

    m, d = x.shape
    matings = (n + 1) // 2
    a, b = rng.integers(0, m, size=(2, 2 * matings))
    better = np.where(rank[a] != rank[b], rank[a] < rank[b],
                      np.where(crowd[a] != crowd[b], crowd[a] > crowd[b], rng.random(2 * matings) < 0.5))
    pairs = x[np.where(better, a, b).reshape(2, matings)]
    lo, hi = np.zeros(d), np.ones(d)
    prob_bin = np.full((matings, 1), 0.5)
    prob_bin[rng.random((matings, 1)) > 0.5] = 0.0
    children = cross_sbx(pairs, lo, hi, np.full((matings, 1), 15.0), np.full((matings, 1), 0.5), prob_bin, random_state=rng)
    crossed = rng.random(matings) < 0.9
    children[:, ~crossed] = pairs[:, ~crossed]
    q = children.reshape(2 * matings, d)[:n]
    mutate = rng.random(n) < 0.9
    q[mutate] = mut_pm(q[mutate], lo, hi, np.full(int(mutate.sum()), 20.0), np.full(int(mutate.sum()), min(0.5, 1 / d)),
                       at_least_once=False, random_state=rng)
    return np.clip(q, 0.0, 1.0)


def test_the_children_are_distributed_as_pymoos():
    # two parents, so that the spread of the children is the operators' and not the luck of
    # the tournaments; per variable, the mean distance of a child from the nearer parent
    # (SBX's and PM's spread: 9% off with SBX's eta 12 for 15) and the share a child keeps
    # a parent's value (no crossover or mutation there: 1 point off with crossover 0.85 for 0.9)
    x = np.array([[0.3, 0.6, 0.05], [0.7, 0.2, 0.1]])
    rank, crowd, n = np.zeros(2, dtype=np.int64), np.ones(2), 200_000

    def spread(children: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        gap = np.abs(children[:, None, :] - x[None, :, :]).min(axis=1)
        return gap.mean(axis=0), (gap == 0).mean(axis=0)

    ours = core.nsga2_offspring(x, rank, crowd, n, 7)
    assert ours.shape == (n, 3) and ((ours >= 0) & (ours <= 1)).all()
    (mean, kept), (want_mean, want_kept) = spread(ours), spread(_offspring_pymoo(x, rank, crowd, n, np.random.default_rng(1)))
    # sampling errors (measured over 16 seeds): 0.2% of the mean distance, 0.1 points of the share
    np.testing.assert_allclose(mean, want_mean, rtol=0.03)
    np.testing.assert_allclose(kept, want_kept, atol=0.005)
    np.testing.assert_array_equal(ours, core.nsga2_offspring(x, rank, crowd, n, 7))
    assert not np.array_equal(ours, core.nsga2_offspring(x, rank, crowd, n, 8))
