"""The one-term Ogden sheet against an independent implementation written here.

The test's own ``W`` is the textbook Ogden energy in the three principal stretches,
``(2/alpha^2)(l1^a + l2^a + l3^a - 3)`` with ``l3 = 1/(l1 l2)``; its derivatives are
taken by complex steps (first) and central differences of complex steps (second),
never by the package's formulas. The solved pocket must satisfy the Euler-Lagrange
equation ``d(r s W_1)/dr = W_2`` of that ``W`` along the profile, and ``alpha = 2``
must be the neo-Hookean sheet.
"""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model.materials import NeoHookean, Ogden


def W_ref(l1, l2, alpha):
    l3 = 1.0 / (l1 * l2)
    return 2.0 / alpha**2 * (l1**alpha + l2**alpha + l3**alpha - 3.0)


def d1(f, x, h=1e-20):
    """df/dx by a complex step (exact to rounding)."""
    return f(x + 1j * h).imag / h


def ref_derivs(l1, l2, alpha, h=1e-5):
    W1 = d1(lambda a: W_ref(a, l2, alpha), l1)
    W2 = d1(lambda b: W_ref(l1, b, alpha), l2)
    W11 = (
        d1(lambda a: W_ref(a, l2, alpha), l1 + h) - d1(lambda a: W_ref(a, l2, alpha), l1 - h)
    ) / (2 * h)
    W12 = (
        d1(lambda a: W_ref(a, l2 + h, alpha), l1) - d1(lambda a: W_ref(a, l2 - h, alpha), l1)
    ) / (2 * h)
    return W1, W2, W11, W12


@pytest.mark.parametrize("alpha", [2.0, 2.7, 4.0, 6.0])
def test_energy_and_derivatives_match_the_reference(alpha):
    rng = np.random.default_rng(7)
    m = Ogden(alpha)
    for l1, l2 in rng.uniform(0.3, 4.0, size=(25, 2)):
        assert m.W(l1, l2) == pytest.approx(W_ref(l1, l2, alpha), rel=1e-13)
        np.testing.assert_allclose(
            m.derivs(l1, l2), ref_derivs(l1, l2, alpha), rtol=1e-7, atol=1e-8
        )


def test_derivatives_take_arrays_as_the_batch_solver_needs():
    m = Ogden(3.5)
    a, b = np.array([0.5, 1.0, 2.5]), np.array([3.0, 1.0, 0.4])
    got = np.array(m.derivs(a, b))
    want = np.array([m.derivs(float(x), float(y)) for x, y in zip(a, b, strict=True)]).T
    np.testing.assert_allclose(got, want, rtol=1e-14)
    np.testing.assert_allclose(m.l1_free_vec(b), b**-0.5)
    assert abs(ref_derivs(m.l1_free(2.0), 2.0, 3.5)[0]) < 1e-12  # W_1 = 0 at the hole


def test_alpha_2_is_neo_hookean():
    o, n = Ogden(2.0), NeoHookean()
    for l1, l2 in [(1.3, 0.7), (0.4, 2.5), (3.0, 3.0)]:
        np.testing.assert_allclose(o.derivs(l1, l2), n.derivs(l1, l2), rtol=1e-13)
    for r_c, T in [(0.4, 0.0), (0.2, 0.15), (0.6, 0.08)]:
        a = cs.equilibrium(r_c, T, material="ogden(alpha=2)")
        b = cs.equilibrium(r_c, T, material="neo-hookean")
        assert a.r_h == pytest.approx(b.r_h, rel=1e-9) and a.mu_c == pytest.approx(b.mu_c, rel=1e-8)
    assert cs.release_tension(0.3, 0.8, material="ogden(alpha=2)") == pytest.approx(
        cs.release_tension(0.3, 0.8, material="neo-hookean"), rel=1e-8
    )


@pytest.mark.parametrize("alpha,r_c,T", [(3.0, 0.4, 0.1), (5.0, 0.3, 0.2), (2.5, 0.2, 0.2)])
def test_the_solved_pocket_obeys_the_reference_euler_lagrange_equation(alpha, r_c, T):
    e = cs.equilibrium(r_c, T, material=f"ogden(alpha={alpha})", rtol=1e-10)
    p = e.profile(4000)
    r, R = np.asarray(p.r), np.asarray(p.R)
    for lo, hi, s in ((e.r_c, e.r_h, -1.0), (e.r_h, e.r_m, 1.0)):  # regions 2 and 3
        k = np.flatnonzero((r > lo) & (r < hi))[5:-5]
        rr, RR = r[k], R[k]
        l1, l2 = s * np.gradient(RR, rr), RR / rr
        W1 = np.array([ref_derivs(a, b, alpha)[0] for a, b in zip(l1, l2, strict=True)])
        W2 = np.array([ref_derivs(a, b, alpha)[1] for a, b in zip(l1, l2, strict=True)])
        lhs = np.gradient(rr * s * W1, rr)
        inner = slice(10, -10)
        np.testing.assert_allclose(lhs[inner], W2[inner], atol=2e-3 * np.abs(W2).max())
    # the boundary conditions of the reference W: free hole, T_ext at the rim
    a_h = cs.get_material(f"ogden(alpha={alpha})").l1_free(e.R_h / e.r_h)
    assert abs(ref_derivs(a_h, e.R_h / e.r_h, alpha)[0]) < 1e-10
    assert abs(p.T_r[-1]) == pytest.approx(T, rel=1e-6)


def test_a_scene_and_the_catalogue_know_ogden():
    from conftest import base_scene

    sc = cs.scene_from_dict(base_scene(material={"model": "ogden", "alpha": 4.0}))
    assert repr(sc.material) == "ogden(alpha=4)" and sc.inputs()["material"]["alpha"] == 4.0
    res = cs.simulate(sc)
    assert res.stop_reason in ("ejection", "end of push")
    with pytest.raises(cs.SceneError, match=r"material.alpha = 1.5: must be in \[2, 6\]"):
        cs.scene_from_dict(base_scene(material={"model": "ogden", "alpha": 1.5}))
    assert any(line.startswith("ogden: one-term Ogden") for line in cs.model.catalog.describe())
