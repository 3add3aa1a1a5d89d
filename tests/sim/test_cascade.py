"""The cascade as a pure function, on synthetic friction curves (incl. back-slip)."""

import math

import pytest

from ctrt_sim.sim.cascade import R_C_MIN, ejection_r_c, run_cascade


def test_rising_mu_ejects_at_T_max_root():
    def tmax(x):
        return 1.0 - x  # falls with r_c

    def mu(x):
        return math.inf if tmax(x) <= 0.3 else 0.5 + (x - 0.4)

    c = run_cascade(0.4, 0.3, mu, tmax, mu_k=0.45)
    assert c.kind == "ejection" and c.r_c == pytest.approx(0.7, abs=1e-12)
    mus = [m for _, m in c.states]
    assert all(b > a for a, b in zip(mus, mus[1:], strict=False))
    assert len(c.states) == 40
    assert ejection_r_c(0.3, 0.4, tmax) == pytest.approx(0.7)


def test_falling_mu_resticks_exactly_at_mu_k():
    def tmax(x):
        return 1.0 - x

    def mu(x):
        return 0.6 - 2.0 * (x - 0.4)

    c = run_cascade(0.4, 0.3, mu, tmax, mu_k=0.45)
    assert c.kind == "restick"
    assert c.r_c == pytest.approx(0.4 + 0.15 / 2.0, abs=1e-12)


def test_back_slip_shrinks_r_c_until_kinetic_friction_holds():
    # mu_c < -mu_s means the bottom tension wins; r_c shrinks until mu_c >= -mu_k
    def mu(x):
        return -0.8 + 2.0 * (0.5 - x)

    c = run_cascade(0.5, 0.0, mu, lambda x: 1.0, mu_k=0.5, direction=-1)
    assert c.kind == "restick"
    assert c.r_c == pytest.approx(0.5 - 0.15, abs=1e-12)
    assert all(x <= 0.5 for x, _ in c.states) and c.r_c > R_C_MIN
