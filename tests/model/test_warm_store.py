"""Warm starts belong to their caller: a solve without a store depends on its arguments
alone, a store saves integrations along a path, and the simulator owns one per run."""

import pytest

import ctrt_sim as cs
from ctrt_sim.model import _dop853, _general
from ctrt_sim.model import materials as mm


def _path(r_c, Ts, mat, warm):
    out, q = [], None
    for T in Ts:
        out.append(cs.equilibrium(r_c, T, material=mat, q_guess=q, warm=warm))
        q = out[-1].q
    return out


@pytest.mark.parametrize("mat", ["neo-hookean", mm.MooneyRivlin(0.1), mm.Gent(30.0)], ids=repr)
def test_a_warm_store_along_a_push_saves_integrations(mat):
    r_c, n = 0.4, 200
    T_rel = cs.release_tension(r_c, 0.6, material=mat)
    Ts = [T_rel * (k + 1) / n for k in range(n - 1)]
    _general.clear_caches()
    c0 = _dop853.counts()["integrations"]
    ref = [cs.equilibrium(r_c, T, material=mat) for T in Ts]
    cold = _dop853.counts()["integrations"] - c0
    _general.clear_caches()
    c0 = _dop853.counts()["integrations"]
    got = _path(r_c, Ts, mat, {})
    warm = _dop853.counts()["integrations"] - c0
    assert warm <= 0.5 * cold, (warm, cold)
    for a, b in zip(got, ref, strict=True):
        for k in ("r_h", "R_h", "mu_c"):
            assert getattr(a, k) == pytest.approx(getattr(b, k), rel=2e-8), k


def test_without_a_store_a_solve_does_not_depend_on_earlier_ones():
    mat = mm.Gent(30.0)
    Ts = [0.01 * k for k in range(1, 15)]
    first = _path(0.4, Ts, mat, None)
    _path(0.4, [0.05, 0.1, 0.12], mat, {})  # other solves in between, with their own store
    again = _path(0.4, Ts, mat, None)
    assert [(e.q, e.r_h, e.mu_c) for e in first] == [(e.q, e.r_h, e.mu_c) for e in again]
    # the same path with a fresh store each time gives the same numbers too
    assert [e.mu_c for e in _path(0.4, Ts, mat, {})] == [e.mu_c for e in _path(0.4, Ts, mat, {})]
