"""Materials of a user's that soften at strong stretch, for the tests of limit points and
of ``mu_c < 0`` at rest (declared as a user would, through the extension contract), and a
small design file that uses one of them."""

import numpy as np

import ctrt_sim as cs


class SoftLog(cs.InvariantMaterial):
    """W = (A/2) ln(1 + (I1 - 3)/A): softens at strong stretch (neo-Hookean at small)."""

    name = "softlog-test"
    parameters = (cs.Parameter("A", default=1.0, low=0.0, low_open=True, meaning="softening"),)

    def psi(self, I1, I2):
        return 0.5 * self.A * np.log(1.0 + (I1 - 3.0) / self.A)

    def psi_derivs(self, I1, I2):
        d = 1.0 + (I1 - 3.0) / self.A
        return 0.5 / d, 0.0, -0.5 / (self.A * d * d), 0.0, 0.0


class Ogden1(cs.Material):
    """One-term Ogden with any alpha > 0 (as a user would declare it)."""

    name = "ogden-any-test"
    parameters = (cs.Parameter("alpha", default=2.0, low=0.0, low_open=True, meaning="exponent"),)

    def W(self, a, b):
        al = self.alpha
        return 2.0 / al**2 * (a**al + b**al + (a * b) ** -al - 3.0)

    def derivs(self, a, b):
        al, p = self.alpha, 2.0 / self.alpha
        c = (a * b) ** -al
        return (
            p * (a ** (al - 1.0) - c / a),
            p * (b ** (al - 1.0) - c / b),
            p * ((al - 1.0) * a ** (al - 2.0) + (al + 1.0) * c / (a * a)),
            2.0 * c / (a * b),
        )


DESIGN = """\
[design]
name = "a softening sheet"
[coin]
diameter_mm = 24.26
[sheet]
model = "softlog-test"
A = 1.0
shear_modulus_MPa = 0.4
thickness_mm = 0.2
[friction]
static = { uniform = [0.7, 1.0] }
kinetic_ratio = 0.8
[goal]
max_pull_N = 4.0
min_pull_N = 0.5
[search]
r_c = [0.45, 0.7]
samples = 400
seed = 1
"""
