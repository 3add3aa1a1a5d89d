"""Strain energies (paper Eqs. 1, 5, 21): derivatives, the small-strain limit, the
tension-free stretch at the hole."""

import numpy as np
import pytest

from ctrt_sim.model import materials as mm
from ctrt_sim.model.material import InvariantMaterial


class _Coupled(InvariantMaterial):
    """Every derivative of psi(I1, I2) non-zero: the chain rule's every term is used."""

    name = "coupled-test"

    def psi(self, I1, I2):  # noqa: N803
        x, y = I1 - 3.0, I2 - 3.0
        return 0.4 * x + 0.1 * y + 0.05 * x * x + 0.03 * x * y + 0.02 * y * y

    def psi_derivs(self, I1, I2):  # noqa: N803
        x, y = I1 - 3.0, I2 - 3.0
        return 0.4 + 0.1 * x + 0.03 * y, 0.1 + 0.03 * x + 0.04 * y, 0.1, 0.03, 0.04


MATERIALS = [mm.Hookean(), mm.NeoHookean(), mm.MooneyRivlin(0.3), mm.Gent(20.0), _Coupled()]


@pytest.mark.parametrize("mat", MATERIALS, ids=repr)
def test_arrays_give_the_floats_derivatives(mat):
    a, b = np.array([1.3, 0.7, 1.0, 2.0]), np.array([0.8, 1.6, 1.0, 2.0])
    for k, v in enumerate(mat.derivs(a, b)):
        want = [mat.derivs(float(x), float(y))[k] for x, y in zip(a, b, strict=True)]
        assert np.allclose(v, want, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("mat", MATERIALS, ids=repr)
def test_material_derivatives_match_finite_differences(mat):
    for a, b in [(1.3, 0.8), (0.7, 1.6), (1.0, 1.0), (2.0, 2.0)]:
        h = 1e-5
        W1, W2, W11, W12 = mat.derivs(a, b)
        assert W1 == pytest.approx(
            (mat.W(a + h, b) - mat.W(a - h, b)) / (2 * h), rel=1e-6, abs=1e-8
        )
        assert W2 == pytest.approx(
            (mat.W(a, b + h) - mat.W(a, b - h)) / (2 * h), rel=1e-6, abs=1e-8
        )
        d11 = (mat.derivs(a + h, b)[0] - mat.derivs(a - h, b)[0]) / (2 * h)
        d12 = (mat.derivs(a, b + h)[0] - mat.derivs(a, b - h)[0]) / (2 * h)
        assert W11 == pytest.approx(d11, rel=1e-6)
        assert W12 == pytest.approx(d12, rel=1e-6, abs=1e-8)


@pytest.mark.parametrize("mat", [mm.NeoHookean(), mm.MooneyRivlin(0.3), mm.Gent(20.0)], ids=repr)
def test_every_model_reduces_to_hookean_at_small_strain(mat):
    """Paper: all hyperelastic models reduce to Eq. (5) at small strains (G = 1 here)."""
    hk = mm.Hookean()
    for da, db in [(1e-3, 0), (0, 1e-3), (1e-3, -2e-3)]:
        a, b = 1 + da, 1 + db
        assert mat.W(a, b) == pytest.approx(hk.W(a, b), rel=5e-3)


def test_l1_free_is_zero_radial_tension():
    for mat in [mm.NeoHookean(), mm.MooneyRivlin(0.3), mm.Gent(20.0), mm.Hookean()]:
        for b in (0.8, 1.0, 1.7, 2.5):
            a = mat.l1_free(b)
            assert abs(mat.W1(a, b)) < 1e-12
    assert mm.NeoHookean().l1_free(4.0) == pytest.approx(0.5)  # sqrt(r_h / R_h)
