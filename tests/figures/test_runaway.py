"""The runaway figure: the sign of d mu_c / d r_c at fixed T_ext is the model's, checked
against scalar solves, and the boundary at rest is where the claim stops holding."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.figures.runaway import build_runaway, runaway_data, slope_map
from ctrt_sim.model.catalog import shipped


@pytest.fixture(scope="module")
def data():
    return runaway_data(n_r=40, n_s=16)


def _slope(mat, r, T, h=1e-5):
    return (
        cs.equilibrium(r + h, T, material=mat).mu_c - cs.equilibrium(r - h, T, material=mat).mu_c
    ) / (2 * h)


def test_the_claim_holds_for_hookean_and_neo_hookean_sheets(data):
    for p in data["panels"][:2]:
        assert p["boundary_at_rest"] is None
        assert np.nanmin(p["slope"]) > 0  # mu_c rises with r_c everywhere


@pytest.mark.parametrize("k, lo, hi", [(2, 0.26, 0.30), (3, 0.34, 0.38)])
def test_strain_stiffening_sheets_fall_below_a_boundary(data, k, lo, hi):
    p = data["panels"][k]
    b = p["boundary_at_rest"]
    assert lo < b < hi  # Mooney-Rivlin 0.1: ~0.28; Gent J_m = 30: ~0.36
    mat = cs.get_material(p["model"], **p["params"])
    assert _slope(mat, b - 0.02, 0.0) < 0 < _slope(mat, b + 0.02, 0.0)


def test_the_map_sign_agrees_with_scalar_solves():
    mat = cs.get_material("mooney-rivlin", C01_over_C10=0.1)
    r_c = np.linspace(0.1, 0.6, 26)
    s = np.array([0.0, 0.3, 0.6])
    d = slope_map("mooney-rivlin", {"C01_over_C10": 0.1}, r_c, s)
    for i, j in [(0, 3), (0, 20), (1, 5), (1, 18), (2, 2), (2, 15)]:
        T = d["T"][i, j]
        assert np.sign(d["slope"][i, j]) == np.sign(_slope(mat, r_c[j], T)), (i, j)


def test_the_figure_draws(data):
    fig = build_runaway(data)
    n = len(data["panels"])
    assert n == len(shipped()) and len(fig.axes) == n + n % 2  # a spare panel: the legend
    assert all(
        ax.get_xlabel() or ax.get_ylabel() or ax.get_title() or ax.get_legend() for ax in fig.axes
    )
