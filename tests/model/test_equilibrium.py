"""General hyperelastic shooting (paper Sect. 2.2): agreement with the Hookean
closed form, tolerance honoured, the paper's comparisons, hard cases."""

import math
import warnings

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model import materials as mm

MATS = [
    "neo-hookean",
    mm.MooneyRivlin(0.1),
    mm.Gent(30.0),
]


class HookeanByShooting(mm.Material):
    """The Hookean energy, but not a ``Hookean`` instance: forces the general solver."""

    name = "hookean-by-shooting"
    _h = mm.Hookean()

    def W(self, a, b):
        return self._h.W(a, b)

    def derivs(self, a, b):
        return self._h.derivs(a, b)


@pytest.mark.parametrize("r_c, T_ext", [(0.5, 0.0), (0.5, 0.1), (0.4, 0.2), (0.7, 0.05)])
def test_general_solver_reproduces_hookean_closed_form(r_c, T_ext):
    ref = cs.equilibrium(r_c, T_ext, material="hookean")
    got = cs.equilibrium(r_c, T_ext, material=HookeanByShooting(), rtol=1e-10)
    assert ref.valid and got.valid
    for k in ("r_h", "R_h", "mu_c", "T_bottom", "T_top"):
        assert getattr(got, k) == pytest.approx(getattr(ref, k), rel=1e-8), k
    assert cs.T_max(r_c, material=HookeanByShooting()) == pytest.approx(
        cs.T_max(r_c, material="hookean"), rel=1e-8
    )
    h = cs.equilibrium_at_hole(r_c, ref.r_h, material=HookeanByShooting(), rtol=1e-10)
    assert h.T_ext == pytest.approx(T_ext, abs=1e-9)


def test_general_solver_sees_the_hookean_fold_fail():
    r_c = 0.25
    with pytest.raises(cs.NoEquilibriumError):
        # near T_max the Hookean fold has R' >= 0: the shooting cannot build it
        cs.equilibrium(r_c, 0.99 * cs.T_max(r_c, material="hookean"), material=HookeanByShooting())


@pytest.mark.parametrize("rtol", [1e-4, 1e-6, 1e-8, 1e-10])
@pytest.mark.parametrize(
    "r_c, frac", [(0.03, 0.2), (0.2, 0.5), (0.4, 0.7), (0.5, 0.0), (0.8, 0.3), (0.4, 0.999)]
)
def test_rtol_is_honoured(rtol, r_c, frac):
    T = frac * cs.T_max(r_c, rtol=1e-12)
    ref = cs.equilibrium(r_c, T, rtol=1e-12)
    e = cs.equilibrium(r_c, T, rtol=rtol)
    for k in ("r_h", "R_h", "mu_c"):
        assert abs(getattr(e, k) / getattr(ref, k) - 1) <= 10 * rtol, k


def test_rtol_actually_changes_the_answer():
    """The tolerance test above could pass vacuously if rtol were ignored."""
    a = cs.equilibrium(0.3, 0.1, rtol=1e-3)
    b = cs.equilibrium(0.3, 0.1, rtol=1e-11)
    assert a.mu_c != b.mu_c


def test_fig15_hookean_and_neo_hookean_hole_radius_within_20_percent():
    """Fig. 15: < 20 % apart. Holds for r_c >= 0.11 (the trick uses 0.2 < r_c < 0.5);
    at more extreme stretch the gap grows (29 % at r_c = 0.02), see README."""
    for r_c in np.linspace(0.11, 0.95, 15):
        h = cs.equilibrium(r_c, 0.0, material="hookean").R_h
        n = cs.equilibrium(r_c, 0.0, material="neo-hookean").R_h
        assert abs(n - h) / h < 0.20
    h = cs.equilibrium(0.05, 0.0, material="hookean").R_h
    assert abs(cs.equilibrium(0.05, 0.0).R_h - h) / h > 0.2


@pytest.mark.parametrize("mat", MATS, ids=repr)
def test_fig17_curves_end_where_R_h_is_one(mat):
    r_c = 0.4
    tmax = cs.T_max(r_c, material=mat)
    e = cs.equilibrium(r_c, tmax * (1 - 1e-10), material=mat)
    assert e.R_h == pytest.approx(1.0, abs=1e-6)
    assert e.valid and math.isfinite(e.mu_c) and e.mu_c > 2
    with pytest.raises(cs.NoEquilibriumError):
        cs.equilibrium(r_c, tmax * 1.0001, material=mat)


@pytest.mark.parametrize("mat", ["neo-hookean", "hookean"])
def test_fig17_subcritical_mu_c_rises_with_r_c_at_fixed_T_ext(mat):
    T = 0.05
    r_cs = [x for x in np.linspace(0.25, 0.8, 12) if cs.T_max(x, material=mat) > T]
    mus = [cs.equilibrium(x, T, material=mat).mu_c for x in r_cs]
    assert all(b > a for a, b in zip(mus, mus[1:], strict=False))


@pytest.mark.parametrize("mat", MATS, ids=repr)
def test_monotone_in_T_ext(mat):
    r_c = 0.35
    tmax = cs.T_max(r_c, material=mat)
    es = [cs.equilibrium(r_c, T, material=mat) for T in np.linspace(0, 0.98 * tmax, 8)]
    assert all(
        a.r_h > b.r_h and a.R_h < b.R_h and a.mu_c < b.mu_c
        for a, b in zip(es, es[1:], strict=False)
    )


@pytest.mark.parametrize("mat", MATS, ids=repr)
def test_release_tension_hits_mu_s(mat):
    for r_c, mu_s in [(0.3, 0.9), (0.5, 1.1), (0.45, 3.0)]:
        st = cs.release_state(r_c, mu_s, material=mat)
        assert st.valid and st.mu_c == pytest.approx(mu_s, rel=1e-9)
        T = cs.release_tension(r_c, mu_s, material=mat, rtol=1e-12)
        assert st.T_ext == pytest.approx(T, rel=1e-7)
        # round trip (mu_c is steep in T_ext near T_max: solve tightly)
        e = cs.equilibrium(r_c, T, material=mat, rtol=1e-12)
        assert e.mu_c == pytest.approx(mu_s, rel=1e-6)


def test_release_tension_when_the_pocket_cannot_hold():
    mu0 = cs.equilibrium(0.5, 0.0).mu_c
    with pytest.raises(cs.NoEquilibriumError, match="at rest"):
        cs.release_tension(0.5, 0.9 * mu0)


def test_profile_force_balance_neo_hookean():
    e = cs.equilibrium(0.3, 0.12)
    p = e.profile(3000)
    for reg in (2, 3):
        m = p.region == reg
        d = np.gradient(p.T_r[m] * p.R[m], p.R[m], edge_order=2)
        assert np.max(np.abs(d[3:-3] - p.T_phi[m][3:-3])) < 1e-4
    assert p.T_r[p.region == 3][-1] == pytest.approx(0.12, rel=1e-8)
    assert p.R[p.region == 2][-1] == pytest.approx(e.R_h, rel=1e-10)
    assert p.T_r[p.region == 2][-1] == pytest.approx(0.0, abs=1e-10)


def _finite_state(e):
    vals = [e.r_h, e.R_h, e.T_top, e.T_bottom, e.mu_c, e.T_ext]
    return all(math.isfinite(v) for v in vals)


@pytest.mark.parametrize("r_c", [0.03, 0.1, 0.5, 0.9, 0.97])
@pytest.mark.parametrize("mat", ["neo-hookean", mm.MooneyRivlin(0.1), mm.Gent(3000.0)], ids=repr)
def test_hard_range_of_r_c(r_c, mat):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for frac in (0.0, 0.5, 0.999):
            T = frac * cs.T_max(r_c, material=mat)
            e = cs.equilibrium(r_c, T, material=mat)
            assert _finite_state(e) and e.valid
            assert r_c < e.r_h < 1.2 and e.R_h <= 1 + 1e-9


@pytest.mark.parametrize("mat", MATS, ids=repr)
def test_hole_within_1e_minus_6_of_the_coin_edge(mat):
    for r_c in (0.3, 0.5, 0.8):
        e = cs.equilibrium_at_hole(r_c, r_c + 1e-6, material=mat)
        assert _finite_state(e) and e.valid and 2 < e.mu_c < 20
        ref = cs.equilibrium_at_hole(r_c, r_c + 1e-6, material=mat, rtol=1e-12)
        assert e.mu_c == pytest.approx(ref.mu_c, rel=1e-7)
        assert e.T_ext == pytest.approx(cs.T_max(r_c, material=mat), rel=1e-4)


def test_tiny_tension():
    e0 = cs.equilibrium(0.4, 0.0)
    e = cs.equilibrium(0.4, 1e-12)
    assert _finite_state(e) and e.valid
    assert e.r_h == pytest.approx(e0.r_h, rel=1e-9) and e.r_h < e0.r_h + 1e-15
    assert e.mu_c >= e0.mu_c - 1e-12


@pytest.mark.parametrize("r_m", [10.0, 100.0])
def test_large_rim(r_m):
    e = cs.equilibrium(0.4, 0.05, r_m=r_m)
    assert _finite_state(e) and e.valid
    p = e.profile(200)
    assert p.T_r[-1] == pytest.approx(0.05, rel=1e-7)


def test_gent_near_locking():
    # Gent J_m = 10: top stretch 1/r_c = 2.2 gives I1 - 3 = 2*2.2^2 + 2.2^-4 - 3 = 6.7 (locks at 10)
    mat = mm.Gent(10.0)
    for r_c in (1 / 2.2, 0.44, 0.43):
        e = cs.equilibrium(r_c, 0.5 * cs.T_max(r_c, material=mat), material=mat)
        assert _finite_state(e) and e.valid
    # beyond the locking stretch on top of the coin: a clear, typed answer
    for f in (cs.equilibrium, cs.T_max):
        with pytest.raises(cs.NoEquilibriumError, match="beyond the limit"):
            f(0.2, material=mat)
    with pytest.raises(cs.NoEquilibriumError, match="beyond the limit"):
        cs.equilibrium(0.1, 0.0, material=mm.Gent(30.0))


@pytest.mark.parametrize("rtol", [1e-12, 1e-2])
def test_tight_and_loose_rtol(rtol):
    e = cs.equilibrium(0.3, 0.1, rtol=rtol)
    ref = cs.equilibrium(0.3, 0.1, rtol=1e-12)
    assert _finite_state(e) and abs(e.mu_c / ref.mu_c - 1) < max(10 * rtol, 1e-11)


def test_above_T_max_is_a_typed_error():
    with pytest.raises(cs.NoEquilibriumError, match="T_max"):
        cs.equilibrium(0.5, 0.2)
