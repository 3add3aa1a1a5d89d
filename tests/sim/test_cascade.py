"""The slip at frozen tension as pure functions, on synthetic friction curves: exact
re-stick, ejection, a dip between scan samples, a minimum touching mu_k, back-slip."""

import math

import pytest

from ctrt_sim.sim.cascade import (
    N_SCAN,
    R_C_MIN,
    draw_points,
    ejection_r_c,
    falling_at_start,
    minimum,
    resolve_backward,
    resolve_forward,
    scan,
)


def tmax(x):
    return 1.0 - x  # falls with r_c


def test_rising_mu_ejects_where_the_fold_vanishes():
    r_end = ejection_r_c(0.3, 0.4, tmax)
    assert r_end == pytest.approx(0.7, abs=1e-12)
    assert ejection_r_c(0.7, 0.4, tmax) == 0.4  # already at T_max: no slip to make

    def mu(x):
        return 0.5 + (x - 0.4)

    res = resolve_forward(0.4, mu, r_end, mu_k=0.45)
    assert res.kind == "ejection" and res.r_end == r_end and res.r_min == 0.4


def test_falling_mu_resticks_exactly_at_mu_k():
    def mu(x):
        return 0.6 - 2.0 * (x - 0.4)

    res = resolve_forward(0.4, mu, 0.7, mu_k=0.45)
    assert res.kind == "restick" and res.r_end == pytest.approx(0.475, abs=1e-12)


def test_a_dip_between_scan_samples_is_found():
    # mu_c rises, then dips below mu_k in a well narrower than the scan spacing, centred
    # between two samples: no sample is below mu_k, yet the crossing is found, because
    # the dip dents the neighbouring samples and every sampled minimum is refined
    pts = [x for x, _ in scan(lambda x: 0.0, 0.2, 0.8, N_SCAN)]
    centre = 0.5 * (pts[14] + pts[15])
    width = 0.6 * (pts[15] - pts[14])

    def mu(x):
        return 0.7 + 0.2 * (x - 0.2) - 0.25 * math.exp(-(((x - centre) / width) ** 2))

    assert all(mu(x) > 0.6 for x in pts)
    res = resolve_forward(0.2, mu, 0.8, mu_k=0.6)
    assert res.kind == "restick"
    assert mu(res.r_end) == pytest.approx(0.6, abs=1e-9)
    assert pts[14] < res.r_end < centre  # the first crossing, on the way into the dip
    assert res.mu_min < 0.6


def test_a_dip_that_stays_above_mu_k_does_not_stop_the_slip():
    def mu(x):
        return 0.7 - 0.5 * (x - 0.2) + 1.5 * (x - 0.2) ** 2  # minimum 0.658 at x = 0.367

    res = resolve_forward(0.2, mu, 0.8, mu_k=0.6)
    assert res.kind == "ejection"
    assert res.r_min == pytest.approx(0.2 + 0.5 / 3.0, abs=1e-6)
    assert res.mu_min == pytest.approx(0.7 - 0.25 / 6.0, abs=1e-9)


def test_falling_start_at_mu_k_stops_at_once_unless_skipped():
    def mu(x):
        return 0.6 - (x - 0.3) + 4.0 * (x - 0.3) ** 2  # falls from 0.6, minimum at 0.425

    assert falling_at_start(0.3, mu, 0.9)
    res = resolve_forward(0.3, mu, 0.9, mu_k=0.6)  # mu_k = mu_s: stops where it starts
    assert res.kind == "restick" and res.r_end == 0.3
    # a slip that runs away from a minimum touching mu_k is not a re-stick
    x0 = 0.425
    m0 = mu(x0)
    res = resolve_forward(x0, mu, 0.9, mu_k=m0, skip=1e-3)
    assert res.kind == "ejection"


def test_minimum_and_draw_points():
    x, fx = minimum(lambda x: (x - 0.3) ** 2 + 1.0, 0.0, 1.0)
    assert x == pytest.approx(0.3, abs=1e-7) and fx == pytest.approx(1.0)
    pts = draw_points(0.4, 0.5, 10)
    assert (
        pts[0] == 0.4 and len(pts) == 10 and all(b > a for a, b in zip(pts, pts[1:], strict=False))
    )
    assert pts[-1] < 0.5


def test_back_slip_shrinks_r_c_until_kinetic_friction_holds():
    # mu_c < -mu_s means the bottom tension wins; r_c shrinks until mu_c >= -mu_k
    def mu(x):
        return -0.8 + 2.0 * (0.5 - x)

    r = resolve_backward(0.5, mu, mu_k=0.5)
    assert r == pytest.approx(0.5 - 0.15, abs=1e-12) and r > R_C_MIN


def test_a_start_within_the_solve_error_below_mu_k_still_falls_to_it():
    """The slip starts where mu_c = mu_s = mu_k up to the solves' error: at rtol 1e-6 the
    start may read 5e-7 below mu_k. Within the tie (10 rtol) the falling branch is found
    (a creep); with the old fixed tie of 1e-7 it was missed (an ejection)."""
    from ctrt_sim.sim.cascade import MU_TIE, mu_tie

    def mu(x):  # falls from just below 0.6 (noise), minimum 1.6e-4 lower, then rises
        return 0.6 - 5e-7 - 0.0533 * (x - 0.3) + 4.44 * (x - 0.3) ** 2

    tie = mu_tie(1e-6, 0.6)
    assert tie == pytest.approx(1e-5) and mu_tie(1e-10, 0.6) == MU_TIE
    res = resolve_forward(0.3, mu, 0.9, mu_k=0.6, tie=tie)
    assert res.kind == "restick" and res.r_end == 0.3
    assert resolve_forward(0.3, mu, 0.9, mu_k=0.6, tie=MU_TIE).kind == "ejection"


def test_a_back_slip_that_never_stops_says_so():
    """mu_c below -mu_k all the way down: no r_c to stop at (not R_C_MIN as if it held)."""
    assert resolve_backward(0.5, lambda x: -0.8 - x, mu_k=0.5) is None
