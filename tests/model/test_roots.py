"""The root finders: Brent against known roots and scipy's brentq, secant, vectorised
Illinois; every failure is a typed error."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from ctrt_sim.errors import SolverError
from ctrt_sim.model._roots import brent, illinois, secant

CASES = [
    (lambda x: x**3 - 2 * x - 5, 2.0, 3.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 1e-8, -30.0, 5.0),
    (lambda x: math.log(x) + 20.0, 1e-12, 1.0),  # root near 2e-9: relative tolerance matters
    (lambda x: (x - 0.3) ** 3, 0.0, 1.0),  # triple root: slow for interpolation
]


@pytest.mark.parametrize("k", range(len(CASES)))
def test_brent_agrees_with_scipy(k):
    f, a, b = CASES[k]
    ref = brentq(f, a, b, xtol=1e-13, maxiter=200)
    got = brent(f, a, b, xtol=1e-13, maxiter=200)
    assert got == pytest.approx(ref, rel=1e-12, abs=1e-13)


def test_brent_reports_what_it_cannot_do():
    with pytest.raises(SolverError, match="no sign change"):
        brent(lambda x: x * x + 1.0, -1.0, 1.0, what="test")
    with pytest.raises(SolverError, match="not a number"):
        brent(lambda x: math.nan, -1.0, 1.0)
    # an infinite value counts by its sign (mu_c = inf where the fold vanishes)
    assert brent(lambda x: math.inf if x < 0.25 else 0.5 - x, 0.0, 1.0) == pytest.approx(0.5)
    with pytest.raises(SolverError, match="no convergence"):
        brent(lambda x: (x - 0.3) ** 3, 0.0, 1.0, xtol=0.0, rtol=0.0, maxiter=3)
    assert brent(lambda x: x, 0.0, 1.0) == 0.0  # a root at an end


def test_secant_stays_inside_and_falls_back():
    assert secant(lambda x: x * x - 2.0, 1.0, 0.1, 1e-14, 0.0, 2.0) == pytest.approx(math.sqrt(2))
    # a flat start makes the secant useless: Brent takes over
    g = lambda x: max(x - 1.5, 0.0) - 0.1  # noqa: E731
    assert secant(g, 0.1, 0.1, 1e-13, 0.0, 2.0) == pytest.approx(1.6, abs=1e-12)


def test_illinois_solves_many_brackets_at_once():
    c = np.array([0.5, 2.0, 3.0, 10.0])

    def f(x, idx):
        return x * x - c[idx]

    def done(idx, x, fx, a, b):
        return np.abs(fx) < 1e-13

    x = illinois(f, np.zeros(4), np.full(4, 4.0), -c, 16.0 - c, done)
    assert np.allclose(x, np.sqrt(c), rtol=1e-12)
