"""The capstan law (paper Eqs. 16-18, 25) and the physical scales, checked by hand."""

import math

import numpy as np
import pytest

from ctrt_sim.model import capstan, hookean
from ctrt_sim.model.catalog import get_material


def test_mu_c_is_the_capstan_ratio():
    # T_top = T_bottom exp(pi mu): mu_c = ln(T_top / T_bottom) / pi
    assert capstan.mu_c(math.e**math.pi, 1.0) == pytest.approx(1.0)
    assert capstan.mu_c(0.75, 0.75) == 0.0
    assert capstan.mu_c(1.0, 0.0) == math.inf  # nothing under the edge: no hold
    got = capstan.mu_c(np.array([2.0, 1.0]), np.array([1.0, -1.0]))
    assert got[0] == pytest.approx(math.log(2) / math.pi) and got[1] == math.inf


def test_slip_force_vanishes_at_mu_c():
    T_top, T_bottom = 0.25, 0.08
    mu = capstan.mu_c(T_top, T_bottom)
    assert capstan.slip_force(T_top, T_bottom, mu) == pytest.approx(0.0, abs=1e-15)
    assert capstan.slip_force(T_top, T_bottom, mu - 0.1) > 0  # less friction: it slips


@pytest.mark.parametrize("r_c", [0.2, 0.5, 0.8])
def test_top_tension_closed_forms(r_c):
    assert capstan.top_tension(get_material("hookean"), r_c) == pytest.approx(1.5 * (1 - r_c))
    assert capstan.top_tension(get_material("hookean"), r_c) == pytest.approx(hookean.T_top(r_c))
    assert capstan.top_tension(get_material("neo-hookean"), r_c) == pytest.approx(
        0.25 * (1 - r_c**6)
    )


def test_physical_scales():
    # G = 0.4 MPa, h0 = 0.2 mm: T0 = 4 G h0 = 320 N/m
    assert capstan.T0_N_per_m(0.4, 0.2) == pytest.approx(320.0)
    # 0.1 T0 around a rim of radius 1.5 coin radii of a 12 mm coin
    F = capstan.edge_force_N(0.1, 320.0, 1.5, 12.0)
    assert F == pytest.approx(0.1 * 320.0 * 2 * math.pi * 1.5 * 12e-3)
