"""The DOP853 integrator: its coefficient table is scipy's, it meets its tolerance, a
trial stage outside the domain rejects the step while a trajectory that leaves the
domain still raises, and the batch form agrees element by element."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.integrate._ivp import dop853_coefficients as ref

from ctrt_sim.errors import FoldLostError, SolverError
from ctrt_sim.model import _dop853 as D
from ctrt_sim.model import shooting as sh


def test_the_coefficients_are_scipys_table_exactly():
    n, A, B, C, E3, E5 = D._table()
    assert n == ref.N_STAGES
    for i in range(n):
        assert A[i] == [float(x) for x in ref.A[i, :i]], i
    assert B == [float(x) for x in ref.B]
    assert C == [float(x) for x in ref.C[:n]]
    assert E3 == [float(x) for x in ref.E3]
    assert E5 == [float(x) for x in ref.E5]


def _oscillator(t, y):
    return (y[1], -y[0])


@pytest.mark.parametrize("rtol", [1e-3, 1e-6, 1e-9, 1e-12])
def test_meets_its_tolerance_like_scipys_dop853(rtol):
    sol = D.solve(_oscillator, 0.0, 10.0, (0.0, 1.0), rtol, rtol * 1e-3)
    exact = (math.sin(10.0), math.cos(10.0))
    err = max(abs(a - b) for a, b in zip(sol.y, exact, strict=True))
    sp = solve_ivp(_oscillator, (0, 10), (0.0, 1.0), "DOP853", rtol=rtol, atol=rtol * 1e-3)
    sp_err = max(abs(a - b) for a, b in zip(sp.y[:, -1], exact, strict=True))
    assert err <= max(30 * rtol, 3 * sp_err)


def test_output_points_are_hit_exactly():
    ts = [0.5, 1.0, 2.5]
    sol = D.solve(_oscillator, 0.0, 3.0, (0.0, 1.0), 1e-10, 1e-13, t_eval=ts)
    for t, y in zip(ts, sol.ys, strict=True):
        assert y[0] == pytest.approx(math.sin(t), abs=1e-8)


def _decay(t, y):
    """y' = -10 y, defined for y > 0 only (a trial stage of a long step goes below)."""
    if not y[0] > 0.0:
        raise FoldLostError("left the domain")
    return (-10.0 * y[0],)


def test_a_failed_trial_stage_rejects_the_step():
    with pytest.raises(FoldLostError):  # without rejection the long first step raises
        D.solve(_decay, 0.0, 1.0, (1.0,), 1e-8, 1e-14, first_step=1.0)
    sol = D.solve(_decay, 0.0, 1.0, (1.0,), 1e-8, 1e-14, first_step=1.0, reject=sh.REJECT)
    assert sol.y[0] == pytest.approx(math.exp(-10.0), rel=1e-6)


def test_a_trajectory_that_leaves_the_domain_still_raises():
    def ramp(t, y):  # y = 1 - t reaches 0 at t = 1: the domain ends on the trajectory
        if not y[0] > 0.0:
            raise FoldLostError("the fold is lost")
        return (-1.0,)

    with pytest.raises(FoldLostError, match="fold is lost"):
        D.solve(ramp, 0.0, 2.0, (1.0,), 1e-8, 1e-14, reject=sh.REJECT)
    with pytest.raises(SolverError, match="more than"):
        D.solve(_oscillator, 0.0, 1e4, (0.0, 1.0), 1e-12, 1e-15, max_steps=50)


def test_integrations_are_counted():
    c0 = D.counts()
    D.solve(_oscillator, 0.0, 1.0, (0.0, 1.0), 1e-8, 1e-11)
    c1 = D.counts()
    assert c1["integrations"] == c0["integrations"] + 1
    assert c1["rhs_evaluations"] > c0["rhs_evaluations"]


def test_batch_elements_each_meet_the_tolerance_and_a_nan_stays_alone():
    omega = np.array([0.5, 1.0, 4.0, 20.0, np.nan])  # one easy, one hard, one undefined

    def f(s, y, p):
        (w,) = p
        return (w * y[1], -w * y[0])

    c0 = D.counts()
    y = D.solve_batch(f, (np.zeros(5), np.ones(5)), 1e-9, 1e-12, params=(omega,))
    assert D.counts()["batch_integrations"] == c0["batch_integrations"] + 1
    assert np.allclose(y[0][:4], np.sin(omega[:4]), rtol=0, atol=2e-8)
    assert np.isnan(y[0][4]) and np.isnan(y[1][4])


def test_batch_tolerances_per_element_equal_one_batch_per_tolerance():
    """An element with its own rtol/atol gets exactly what a batch at that tolerance gives
    it (equilibrium_batch solves its near-T_max elements tighter in the same batch)."""
    omega = np.array([0.5, 1.0, 4.0, 20.0, 3.0, 7.0])
    rtol = np.array([1e-6, 1e-9, 1e-12, 1e-6, 1e-9, 1e-12])

    def f(s, y, p):
        (w,) = p
        return (w * y[1], -w * y[0])

    y = D.solve_batch(f, (np.zeros(6), np.ones(6)), rtol, 1e-3 * rtol, params=(omega,))
    for r in np.unique(rtol):
        sel = rtol == r
        alone = D.solve_batch(
            f, (np.zeros(sel.sum()), np.ones(sel.sum())), r, 1e-3 * r, params=(omega[sel],)
        )
        for a, b in zip(y, alone, strict=True):
            assert np.array_equal(a[sel], b)
    tight = np.abs(y[0] - np.sin(omega))
    assert tight[2] < tight[0] and tight[5] < tight[3]  # the tighter tolerance is met more closely
