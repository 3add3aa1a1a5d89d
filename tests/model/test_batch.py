"""The batch solver: the same states as the scalar solver, broadcasting, validation."""

import numpy as np
import pytest

import ctrt_sim as cs
from ctrt_sim.model import materials as mm
from ctrt_sim.model.batch import equilibrium_batch, release_tension_batch


@pytest.mark.parametrize("mat", ["neo-hookean", mm.Gent(30.0)], ids=repr)
def test_batch_matches_scalar(mat):
    r_c = np.array([0.3, 0.25, 0.5, 0.75, 0.9])
    T = np.array([0.0, 0.1, 0.1, 0.02, 0.05])
    out = equilibrium_batch(r_c, T, material=mat, rtol=1e-9)
    for i in range(len(r_c)):
        tmax = cs.T_max(r_c[i], material=mat)
        if T[i] >= tmax:
            assert not out["valid"][i] and np.isnan(out["mu_c"][i])
            continue
        e = cs.equilibrium(r_c[i], T[i], material=mat, rtol=1e-11)
        for k in ("r_h", "R_h", "mu_c"):
            assert out[k][i] == pytest.approx(getattr(e, k), rel=1e-8), (i, k)


def test_batch_broadcasts_and_validates():
    out = equilibrium_batch(np.array([[0.3], [0.5]]), np.array([0.0, 0.05, 0.1]))
    assert out["mu_c"].shape == (2, 3)
    with pytest.raises(cs.InputError, match="r_c"):
        equilibrium_batch([0.5, 1.5], 0.0)


def test_batch_and_scalar_paths_agree_on_a_grid():
    r_c = np.array([0.25, 0.4, 0.6])
    out = release_tension_batch(r_c, 1.0)
    for x, T in zip(r_c, out["T_release"], strict=True):
        assert T == pytest.approx(cs.release_tension(x, 1.0), rel=1e-7)
