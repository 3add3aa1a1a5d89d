"""Hookean closed form (paper Sect. 2.1): the paper's numbers, limits, force
balance, energy minimum, Eq. (13), monotonicity and the validity flag."""

import math

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model import hookean as hk

H = "hookean"


def test_paper_rest_state_r_c_half():
    e = cs.equilibrium(0.5, 0.0, material=H)
    assert e.r_h == pytest.approx(0.7727, abs=5e-5)
    assert e.R_h == pytest.approx(0.7727, abs=5e-5)
    assert e.mu_c == pytest.approx(0.6508, abs=5e-5)
    assert e.valid and e.reason is None


def test_paper_mu_c_at_r_h_0_6():
    e = cs.equilibrium_at_hole(0.5, 0.6, material=H)
    assert e.mu_c == pytest.approx(0.804, abs=5e-4)
    assert e.T_ext > 0


def test_eq18_matches_derived_bottom_tension():
    # Eq. (18) written out as the paper prints it
    for r_c, r_h in [(0.5, 0.6), (0.3, 0.5), (0.7, 0.85)]:
        x = math.log(r_h**2 / r_c**2)
        eq18 = math.log((1 - r_c) * (3 * r_c**2 + r_h**2) / (r_h**2 - r_c**2 - r_c * r_h**2 * x))
        assert hk.mu_c(r_c, r_h) == pytest.approx(eq18 / math.pi, rel=1e-13)


def test_top_tension_eq14():
    for r_c in (0.2, 0.5, 0.8):
        e = cs.equilibrium(r_c, 0.0, material=H)
        assert e.T_top == pytest.approx(1.5 * (1 - r_c), rel=1e-14)
        p = e.profile(50)
        assert p.T_r[p.region == 1] == pytest.approx(1.5 * (1 - r_c), rel=1e-12)


@pytest.mark.parametrize("r_c", [1e-3, 1e-2])
def test_limit_r_c_to_zero(r_c):
    e = cs.equilibrium(r_c, 0.0, material=H)
    assert e.r_h < 10 * r_c**0.5 and e.R_h == pytest.approx(e.r_h)
    assert cs.equilibrium(r_c / 10, 0.0, material=H).r_h < e.r_h


@pytest.mark.parametrize("r_c", [0.99, 0.999])
def test_limit_r_c_to_one(r_c):
    e = cs.equilibrium(r_c, 0.0, material=H)
    assert 1 - e.R_h < 3 * (1 - r_c)
    assert r_c < e.r_h < 1


def test_zero_tension_leaves_region_3_undeformed():
    p = cs.equilibrium(0.4, 0.0, material=H).profile(100)
    m = p.region == 3
    np.testing.assert_allclose(p.R[m], p.r[m], rtol=1e-12)
    np.testing.assert_allclose(p.thickness[m], 1.0, rtol=1e-12)
    assert np.max(p.T_r[m]) < 1e-12


def _force_balance_residual(p, region):
    m = p.region == region
    R, Tr, Tp = p.R[m], p.T_r[m], p.T_phi[m]
    d = np.gradient(Tr * R, R, edge_order=2)
    return np.max(np.abs(d[2:-2] - Tp[2:-2]))  # T0 units; tensions here are O(0.1-1)


@pytest.mark.parametrize("T_ext", [0.0, 0.08, 0.15])
def test_force_balance_eq12_in_every_region(T_ext):
    e = cs.equilibrium(0.5, T_ext, material=H)
    p = e.profile(4000)
    for region in (1, 2, 3):
        assert _force_balance_residual(p, region) < 1e-5, region


def test_force_balance_fails_for_a_wrong_profile():
    """The check above can fail: perturb T_phi and it must notice."""
    p = cs.equilibrium(0.5, 0.1, material=H).profile(2000)
    bad = cs.Profile(p.r, p.R, p.T_r, p.T_phi * 1.01, p.thickness, p.region)
    assert _force_balance_residual(bad, 2) > 1e-3


def _energy(r, R, Rp, s):
    """Eq. (6) integrand summed with trapezoids (units 4 pi G h0)."""
    l1 = s * Rp
    l2 = R / r
    w = (l1 - 1) ** 2 + (l2 - 1) ** 2 + (l1 - 1) * (l2 - 1)
    return np.trapezoid(w * r, r)


def test_solution_is_an_energy_minimum():
    # T_ext = 0: no boundary work; perturbations vanish at r_c and keep the fold at r_h.
    r_c = 0.5
    e = cs.equilibrium(r_c, 0.0, material=H)
    A2, B2 = hk.region2_coeffs(r_c, e.r_h)
    r2 = np.linspace(r_c, e.r_h, 4001)
    r3 = np.linspace(e.r_h, 1.2, 4001)

    def F(eps, k):
        phi2 = np.sin(k * np.pi * (r2 - r_c) / (e.r_h - r_c))
        dphi2 = k * np.pi / (e.r_h - r_c) * np.cos(k * np.pi * (r2 - r_c) / (e.r_h - r_c))
        R2 = A2 * r2 + B2 / r2 - 1.5 * r2 * np.log(r2) + eps * phi2
        R2p = A2 - B2 / r2**2 - 1.5 * np.log(r2) - 1.5 + eps * dphi2
        phi3 = (r3 - e.r_h) ** 2
        R3 = r3 + eps * phi3
        R3p = 1 + eps * 2 * (r3 - e.r_h)
        return _energy(r2, R2, R2p, -1) + _energy(r3, R3, R3p, 1)

    for k in (1, 2, 3):
        f0 = F(0.0, k)
        for eps in (1e-3, -1e-3, 1e-2, -1e-2):
            assert F(eps, k) > f0


def test_region_3_relation_eq13():
    """Eq. (13): in region 3, ``1/T_r - K 2 r_h^2/(r^2 - r_h^2)`` is the same at every r.

    Derived from ``R3 = A3 r + B3/r`` with ``T_r(r_h) = 0``, the constant factor is
    ``K = (4 A3 - 3) / (3 (A3 - 1))``; the paper prints Eq. (13) without it
    (its normalisation of T is not stated). The structure, an r-independent
    combination, is what is checked, on the returned profile.
    """
    e = cs.equilibrium(0.5, 0.12, material=H)
    A3, _ = hk.region3_coeffs(e.r_h, e.R_h)
    K = (4 * A3 - 3) / (3 * (A3 - 1))
    p = e.profile(400)
    m = (p.region == 3) & (p.r > e.r_h * 1.05)
    r, Tr = p.r[m], p.T_r[m]
    c = 1 / Tr - K * 2 * e.r_h**2 / (r**2 - e.r_h**2)
    assert np.ptp(c) < 1e-10 * np.mean(np.abs(c))
    # and a wrong factor is noticed
    c_bad = 1 / Tr - 1.05 * K * 2 * e.r_h**2 / (r**2 - e.r_h**2)
    assert np.ptp(c_bad) > 1e-3 * np.mean(np.abs(c_bad))


def test_monotone_in_T_ext():
    r_c = 0.45
    tmax = cs.T_max(r_c, material=H)
    es = [cs.equilibrium(r_c, T, material=H) for T in np.linspace(0, 0.99 * tmax, 12)]
    assert all(a.r_h > b.r_h for a, b in zip(es, es[1:], strict=False))
    assert all(a.R_h < b.R_h for a, b in zip(es, es[1:], strict=False))
    assert all(a.mu_c < b.mu_c for a, b in zip(es, es[1:], strict=False))


def test_T_max_is_where_R_h_reaches_one():
    r_c = 0.5
    tmax = cs.T_max(r_c, material=H)
    e = cs.equilibrium(r_c, tmax * (1 - 1e-9), material=H)
    assert e.R_h == pytest.approx(1.0, abs=1e-6)
    assert e.r_h == pytest.approx(r_c, abs=1e-6)
    with pytest.raises(cs.NoEquilibriumError, match="T_max"):
        cs.equilibrium(r_c, tmax * 1.01, material=H)


def test_validity_flag_for_hookean_breakdown():
    r_c = 0.25
    e = cs.equilibrium(r_c, 0.95 * cs.T_max(r_c, material=H), material=H)
    assert not e.valid and "R'" in e.reason
    p = e.profile(500)
    # the flag is honest: R' does change sign inside region 2
    R2 = p.R[p.region == 2]
    assert np.any(np.diff(R2) > 0)
    ok = cs.equilibrium(r_c, 0.0, material=H)
    assert ok.valid
    assert np.all(np.diff(ok.profile(500).R[p.region == 2]) < 0)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(r_c=0.0), "r_c"),
        (dict(r_c=1.0), "r_c"),
        (dict(r_c=0.5, T_ext=-0.1), "T_ext"),
        (dict(r_c=0.5, T_ext=float("nan")), "T_ext"),
        (dict(r_c=0.5, r_m=0.7), "r_m"),
        (dict(r_c=0.5, rtol=0.0), "rtol"),
        (dict(r_c="half"), "r_c"),
    ],
)
def test_bad_arguments_name_the_argument(kwargs, name):
    with pytest.raises(cs.InputError, match=name):
        cs.equilibrium(material=H, **kwargs)


def test_bad_hole_radius():
    for r_h in (0.5, 0.4, 1.2, 1.5):
        with pytest.raises(cs.InputError, match="r_h"):
            cs.equilibrium_at_hole(0.5, r_h, material=H)
    assert issubclass(cs.InputError, ValueError)


def test_release_tension_hookean_full_precision():
    r_c, mu_s = 0.5, 0.8
    T = cs.release_tension(r_c, mu_s, material=H)
    assert cs.equilibrium(r_c, T, material=H).mu_c == pytest.approx(mu_s, abs=1e-12)
    with pytest.raises(cs.NoEquilibriumError, match="at rest"):
        cs.release_tension(r_c, 0.5, material=H)


def test_equilibrium_prints_readably():
    s = str(cs.equilibrium(0.5, 0.0, material=H))
    assert "r_h=0.7727" in s and "mu_c=0.6508" in s and "valid" in s
