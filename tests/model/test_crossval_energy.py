"""Cross-validation of the neo-Hookean shooting solver against an independent method.

``ctrt_sim`` solves the Euler-Lagrange equation ``d/dr(r s W_1) = W_2`` by shooting
from the hole. :mod:`energy_reference` (no ``ctrt_sim`` code) instead minimises the
discretised total potential (units of 2 pi G h0, lengths in coin radii)

    Pi[R, r_h] = int_{r_c}^{r_m} W(|R'|, R/r) r dr - 2 T_ext R(r_m)^2,
    W = (1/2)(l1^2 + l2^2 + l1^-2 l2^-2 - 3)   (neo-Hookean, units of G),

with ``R(r_c) = 1``, ``R' < 0`` on ``[r_c, r_h]`` and ``R' > 0`` on ``[r_h, r_m]``, over a
Chebyshev polynomial per region and the fold radius ``r_h``. The compared outputs are
``r_h``, ``R_h = R(r_h)`` (coin radii) and ``mu_c = ln(T_top/T_bottom)/pi`` with
``T_top = W_1(L, L)/(4L)``, ``T_bottom = W_1(-R'(r_c+), L)/(4L)``, ``L = 1/r_c``
(tensions in T0 = 4 G h0).
"""

from __future__ import annotations

import functools

import energy_reference as er
import numpy as np
import pytest

import ctrt_sim as cs

# (r_c, T_ext in T0): both stretches of the brief, at rest and under load
STATES = [(0.5, 0.0), (0.5, 0.1), (0.2, 0.0), (0.2, 0.15), (0.35, 0.08)]
RTOL_PKG = 1e-10  # tolerance asked of ctrt_sim
AGREE = 1e-8  # required relative agreement (observed: <= 4e-11)
CONVERGED = 1e-9  # two finest reference levels must agree this well (observed: <= 4e-11)
IDS = [f"rc{r}-T{t}" for r, t in STATES]


@functools.cache
def ref_levels(r_c, T_ext):
    """Reference solutions on the refinement ladder (coarsest first)."""
    return tuple(er.solve_refined(r_c, T_ext))


def ref(r_c, T_ext):
    return ref_levels(r_c, T_ext)[-1]


def rel(a, b):
    return abs(a - b) / abs(b)


@pytest.mark.parametrize(("r_c", "T_ext"), STATES, ids=IDS)
def test_states_are_below_T_max(r_c, T_ext):
    assert T_ext < 0.9 * cs.T_max(r_c, rtol=RTOL_PKG)


@pytest.mark.parametrize(("r_c", "T_ext"), STATES, ids=IDS)
def test_reference_is_converged(r_c, T_ext):
    levels = ref_levels(r_c, T_ext)
    coarse, fine = levels[-2], levels[-1]
    assert fine.N > coarse.N
    for k in er.QUANTITIES:
        assert rel(getattr(coarse, k), getattr(fine, k)) < CONVERGED, k
    # spectral convergence: the coarsest level (N = 16) is already close
    for k in er.QUANTITIES:
        assert rel(getattr(levels[0], k), getattr(fine, k)) < 1e-3, k


@pytest.mark.parametrize(("r_c", "T_ext"), STATES, ids=IDS)
def test_reference_satisfies_unimposed_conditions(r_c, T_ext):
    """The boundary conditions are natural (never imposed): they must come out."""
    s = ref(r_c, T_ext)
    a_free = (s.R_h / s.r_h) ** -0.5  # neo-Hookean W_1 = 0 at the hole
    assert s.l1_hole[0] == pytest.approx(a_free, rel=1e-8)
    assert s.l1_hole[1] == pytest.approx(a_free, rel=1e-8)
    assert s.T_rim == pytest.approx(T_ext, abs=1e-10)  # T_r(r_m) = T_ext
    # T_bottom from the slope and from the discrete reaction dPi/dR(r_c) agree
    assert s.mu_c_flux == pytest.approx(s.mu_c, rel=1e-9)
    assert s.min_hessian_eig > 0.0  # a strict local minimum, not just a stationary point
    assert s.T_top == pytest.approx(0.25 * (1 - r_c**6), rel=1e-14)  # T_top in closed form
    if T_ext == 0.0:  # region 3 unloaded: undeformed, R_h = r_h
        assert s.R_h == pytest.approx(s.r_h, rel=1e-12)


@pytest.mark.parametrize(("r_c", "T_ext"), STATES, ids=IDS)
def test_shooting_matches_energy_minimum(r_c, T_ext):
    s = ref(r_c, T_ext)
    e = cs.equilibrium(r_c, T_ext, material="neo-hookean", r_m=1.2, rtol=RTOL_PKG)
    assert e.valid, e.reason
    for k in er.QUANTITIES:
        got, want = getattr(e, k), getattr(s, k)
        assert rel(got, want) < AGREE, f"{k}: ctrt_sim {got!r} vs reference {want!r}"


@pytest.mark.parametrize(("r_c", "T_ext"), STATES, ids=IDS)
def test_comparison_can_fail_hookean(r_c, T_ext):
    """The comparison discriminates: the Hookean model is far off the neo-Hookean answer."""
    s = ref(r_c, T_ext)
    h = cs.equilibrium(r_c, T_ext, material="hookean", r_m=1.2)
    assert rel(h.r_h, s.r_h) > 1e-3
    assert rel(h.mu_c, s.mu_c) > 1e-2


@pytest.mark.parametrize(("r_c", "T_ext"), [st for st in STATES if st[1] > 0], ids=str)
def test_comparison_resolves_small_load_change(r_c, T_ext):
    """A 1e-5 relative change of T_ext moves the answer by far more than ``AGREE``."""
    s = ref(r_c, T_ext)
    e = cs.equilibrium(r_c, T_ext * (1 + 1e-5), rtol=RTOL_PKG)
    assert max(rel(getattr(e, k), getattr(s, k)) for k in er.QUANTITIES) > 100 * AGREE


def test_reference_gradient_and_hessian():
    """The reference's analytic gradient and Hessian match central differences of Pi."""
    N = 8
    prob = er.PocketEnergy(0.3, 0.1, 1.2, er.get_basis(N))
    x = er.initial_guess(0.3, 1.2, N) + 1e-3 * np.sin(np.arange(2 * N + 1))
    assert prob.valid(x)
    h = 1e-6
    eye = np.eye(x.size)
    g = prob.grad(x)[0]
    g_fd = np.array([(prob.energy(x + h * e) - prob.energy(x - h * e)) / (2 * h) for e in eye])
    np.testing.assert_allclose(g, g_fd, atol=1e-7 * np.abs(g).max())
    H = prob.hessian(x)
    H_fd = np.array([(prob.grad(x + h * e)[0] - prob.grad(x - h * e)[0]) / (2 * h) for e in eye])
    np.testing.assert_allclose(H, H_fd.T, atol=1e-7 * np.abs(H).max())
