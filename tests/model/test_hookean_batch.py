"""The Hookean batch solver (the closed form on whole arrays) gives, cell by cell, what
the scalar closed form gives: the same values within the tolerance and the same
flags (cannot hold at rest, not realizable at r_c < 1/3 near T_max, no fold)."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model import hookean as hk
from ctrt_sim.model.batch import equilibrium_batch, release_tension_batch

H = "hookean"
RTOL = 1e-10  # the closed form is solved to rounding; the scalar path likewise


def _grid(r_c, y):
    R, Y = np.meshgrid(r_c, y)
    return R.ravel(), Y.ravel()


def test_release_cells_equal_the_scalar_solver():
    rc, mu = _grid(np.linspace(0.05, 0.95, 37), np.linspace(0.0, 1.6, 33))
    b = release_tension_batch(rc, mu, material=H)
    seen = set()
    for i, (x, m) in enumerate(zip(rc, mu, strict=True)):
        assert b["mu_rest"][i] == pytest.approx(cs.rest_friction(x, material=H), rel=RTOL)
        try:
            s = cs.release_state(x, m, material=H)
        except cs.CannotHoldError:
            seen.add("cannot_hold")
            assert not b["holds"][i] and np.isnan(b["T_release"][i])
            continue
        except cs.NotRealizableError:
            seen.add("not_realizable")
            assert b["holds"][i] and np.isnan(b["T_release"][i]) and np.isnan(b["r_h"][i])
            continue
        seen.add("holds")
        assert b["holds"][i]
        for k, v in (("T_release", s.T_ext), ("r_h", s.r_h), ("R_h", s.R_h)):
            assert b[k][i] == pytest.approx(v, rel=RTOL, abs=1e-14), (x, m, k)
    assert seen == {"holds", "cannot_hold", "not_realizable"}  # the grid has all three


def test_equilibrium_cells_equal_the_scalar_solver():
    r_c = np.linspace(0.05, 0.95, 31)
    rc, s = _grid(r_c, np.r_[np.linspace(0.0, 1.0, 21), 0.9999, 1.2])
    T = s * hk.T_max(rc, 1.2)
    b = equilibrium_batch(rc, T, material=H)
    flags = set()
    for i, (x, t) in enumerate(zip(rc, T, strict=True)):
        try:
            e = cs.equilibrium(x, t, material=H)
        except cs.NoEquilibriumError:  # at or above T_max
            flags.add("none")
            assert not b["valid"][i] and np.isnan(b["mu_c"][i])
            continue
        assert b["valid"][i] == e.valid, (x, t)
        flags.add(e.valid)
        if not e.valid:  # not realizable: flagged, no values
            assert np.isnan(b["r_h"][i]) and np.isnan(b["mu_c"][i])
            continue
        for k in ("r_h", "R_h", "T_top", "T_bottom", "mu_c"):
            assert b[k][i] == pytest.approx(getattr(e, k), rel=RTOL, abs=1e-14), (x, t, k)
        assert b["T_max"][i] == pytest.approx(cs.T_max(x, material=H), rel=1e-14)
    assert flags == {"none", True, False}
