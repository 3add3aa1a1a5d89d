"""Creep as pure functions, on synthetic friction curves: the least mu_c, the creep
state on the falling branch, and the tension where the creep runs away."""

import pytest

from ctrt_sim.sim.creep import creep_r_c, least_mu, runaway_tension


def mu_of(T):
    """A falling-then-rising mu_c(r_c) whose minimum rises with T (like Mooney-Rivlin)."""
    return lambda x: 0.5 + 2.0 * T + 3.0 * (x - 0.3) ** 2 - 0.2 * (x - 0.1)


def test_least_mu_finds_the_interior_minimum():
    x, m = least_mu(mu_of(0.0), 0.1, 0.9)
    assert x == pytest.approx(0.3 + 0.2 / 6.0, abs=1e-6)
    assert m == pytest.approx(mu_of(0.0)(x), abs=1e-15)


def test_creep_state_is_on_the_falling_branch_at_mu_s():
    f = mu_of(0.02)
    x_min, _ = least_mu(f, 0.1, 0.9)
    for guess in (None, 0.2):
        r = creep_r_c(f, 0.1, x_min, mu_s=0.6, guess=guess)
        assert f(r) == pytest.approx(0.6, abs=1e-12) and 0.1 < r < x_min
    assert creep_r_c(f, 0.1, x_min, mu_s=0.3) == x_min  # the minimum itself: running away


def test_runaway_is_where_the_least_mu_c_reaches_mu_k():
    mu_k = 0.6

    def g(T):
        return least_mu(mu_of(T), 0.1, 0.9)[1] - mu_k

    T = runaway_tension(g, 0.0, 0.2)
    x, m = least_mu(mu_of(T), 0.1, 0.9)
    assert m == pytest.approx(mu_k, abs=1e-10) and m >= mu_k  # just past it
    assert runaway_tension(g, 0.0, 0.01) is None  # not within this push
