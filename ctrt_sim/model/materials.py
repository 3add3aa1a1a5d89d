"""The shipped materials: Hookean, neo-Hookean, Mooney-Rivlin, Gent and one-term Ogden.

Each class declares itself (name, description, parameters, limits, title,
style; see :class:`~ctrt_sim.model.material.Material`) and gives ``W`` and its
derivatives in units of the small-strain shear modulus ``G`` (``G = 1``).
:data:`SHIPPED` lists them in the order ``ctrt-sim materials`` and the figures
show them; adding a model means adding one class here and its name to
:data:`SHIPPED` (a model from outside the package uses
:func:`ctrt_sim.register_material` or an entry point instead).
"""

from __future__ import annotations

import math

from .material import InvariantMaterial, Material, Parameter, radial_tension  # noqa: F401


class Hookean(Material):
    """Paper Eq. (5): ``W = 2[(l1-1)^2 + (l2-1)^2 + (l1-1)(l2-1)]`` (G = 1)."""

    name = "hookean"
    title = "Hookean"
    description = (
        "small-strain (quadratic) elasticity, paper Eq. (5); solved in closed form (Table 1, Eq. 8)"
    )
    limits = (
        "not realizable at strong stretch near T_max (r_c < 1/3: R' >= 0 inside region 2, "
        "paper Sect. 2.1.3): use neo-hookean or mooney-rivlin for r_c < 1/3"
    )
    style = dict(color="black", lw=1.4, alpha=1.0, zorder=3.0)
    solver = "closed-form"

    def W(self, a, b):
        return 2.0 * ((a - 1) ** 2 + (b - 1) ** 2 + (a - 1) * (b - 1))

    def derivs(self, a, b):
        return 4.0 * a + 2.0 * b - 6.0, 4.0 * b + 2.0 * a - 6.0, 4.0, 2.0

    def l1_free(self, b):
        a = 0.5 * (3.0 - b)
        return a if a > 0 else math.nan

    def l1_free_vec(self, b):
        import numpy as np

        a = 0.5 * (3.0 - np.asarray(b, dtype=float))
        return np.where(a > 0, a, np.nan)


class NeoHookean(InvariantMaterial):
    """Paper Eq. (21): ``W = (1/2)(I1 - 3)`` (G = 1). Closed-form derivatives."""

    name = "neo-hookean"
    title = "neo-Hookean"
    description = "ideal rubber, W = (G/2)(I1 - 3), paper Eq. (21); the default"
    # a wide translucent band at the bottom: the other models' thinner lines stay visible
    style = dict(color="tab:blue", lw=5.5, alpha=0.4, zorder=1.0)

    def psi(self, I1, I2):
        return 0.5 * (I1 - 3.0)

    def psi_derivs(self, I1, I2):
        return 0.5, 0.0, 0.0, 0.0, 0.0

    def derivs(self, a, b):
        ia, ib = 1.0 / a, 1.0 / b
        ia2, ib2 = ia * ia, ib * ib
        return (
            a - ia2 * ia * ib2,
            b - ia2 * ib2 * ib,
            1.0 + 3.0 * ia2 * ia2 * ib2,
            2.0 * ia2 * ia * ib2 * ib,
        )

    def l1_free(self, b):
        return b**-0.5

    def l1_free_vec(self, b):
        return b**-0.5


class MooneyRivlin(InvariantMaterial):
    """Rivlin's Eq. (1) truncated at C10, C01: ``W = C10 (I1-3) + C01 (I2-3)``.

    Normalised to ``G = 2 (C10 + C01) = 1``; the parameter is ``C01_over_C10 >= 0``.
    """

    name = "mooney-rivlin"
    title = "Mooney-Rivlin"
    description = (
        "Rivlin's Eq. (1) to first order in both invariants, W = C10 (I1 - 3) + C01 (I2 - 3)"
    )
    parameters = (
        Parameter(
            "C01_over_C10",
            default=0.1,
            low=0.0,
            meaning="weight of the I2 term (0: neo-Hookean)",
            symbol="$C_{01}/C_{10}$",
        ),
    )
    style = dict(color="tab:orange", lw=2.4, alpha=1.0, zorder=2.0)

    def psi(self, I1, I2):
        k = self.C01_over_C10
        return ((I1 - 3.0) + k * (I2 - 3.0)) / (2.0 * (1.0 + k))

    def psi_derivs(self, I1, I2):
        k = self.C01_over_C10
        return 1.0 / (2.0 * (1.0 + k)), k / (2.0 * (1.0 + k)), 0.0, 0.0, 0.0


class Gent(InvariantMaterial):
    """Gent: ``W = -(J_m/2) ln(1 - (I1-3)/J_m)`` (G = 1); locks as ``I1 -> 3 + J_m``.

    Outside the locking limit the energy is undefined: derivatives become ``nan``
    and the solver reports the state as not realizable.
    """

    name = "gent"
    title = "Gent"
    description = (
        "strain-stiffening rubber, W = -(G J_m/2) ln(1 - (I1 - 3)/J_m), locking as I1 -> 3 + J_m"
    )
    parameters = (
        Parameter(
            "J_m",
            default=30.0,
            low=0.0,
            low_open=True,
            meaning="locking limit of I1 - 3 (large: neo-Hookean)",
            symbol="$J_m$",
        ),
    )
    limits = (
        "locks: no sheet with I1 - 3 >= J_m; on the coin I1 - 3 = 2/r_c^2 + r_c^4 - 3, so "
        "r_c must exceed the locking radius (about 0.246 for J_m = 30): use a larger J_m"
    )
    style = dict(color="#118811", lw=1.5, alpha=1.0, zorder=3.5)

    def psi(self, I1, I2):
        x = 1.0 - (I1 - 3.0) / self.J_m
        return -0.5 * self.J_m * math.log(x) if x > 0 else math.inf

    def psi_derivs(self, I1, I2):
        x = 1.0 - (I1 - 3.0) / self.J_m
        if isinstance(x, float):
            if x <= 0:
                return math.nan, 0.0, math.nan, 0.0, 0.0
        else:  # arrays (batch solver): nan beyond the locking stretch
            import numpy as np

            x = np.where(x > 0, x, np.nan)
        return 0.5 / x, 0.0, 0.5 / (self.J_m * x * x), 0.0, 0.0


class Ogden(Material):
    """One-term Ogden: ``W = (2/alpha^2)(l1^alpha + l2^alpha + l3^alpha - 3)`` (G = 1).

    ``l3 = 1/(l1 l2)``; ``alpha = 2`` is neo-Hookean, a larger ``alpha`` stiffens at
    strong stretch. With ``p = 2/alpha``:
    ``W_1 = p (l1^(alpha-1) - l1^(-alpha-1) l2^-alpha)``,
    ``W_11 = p ((alpha-1) l1^(alpha-2) + (alpha+1) l1^(-alpha-2) l2^-alpha)``,
    ``W_12 = 2 l1^(-alpha-1) l2^(-alpha-1)`` (``W_2``, ``W_22`` by symmetry). The
    tension-free radial stretch at the hole is ``l1 = l2^(-1/2)`` for every ``alpha``.
    """

    name = "ogden"
    title = "Ogden"
    description = "one-term Ogden, W = (2G/alpha^2)(l1^alpha + l2^alpha + l3^alpha - 3)"
    parameters = (
        Parameter(
            "alpha",
            default=3.0,
            low=2.0,
            high=6.0,
            meaning="Ogden exponent (2: neo-Hookean; larger: stiffer at strong stretch)",
            symbol=r"$\alpha$",
        ),
    )
    limits = (
        "alpha in [2, 6]: below 2 the edge tension peaks before the fold vanishes (a snap "
        "that T_max does not describe); above 6 the energy grows too steeply to integrate "
        "at strong stretch"
    )
    style = dict(color="tab:purple", lw=1.6, alpha=1.0, zorder=3.2)

    def W(self, a, b):
        al = self.alpha
        return 2.0 / (al * al) * (a**al + b**al + (a * b) ** -al - 3.0)

    def derivs(self, a, b):
        al, p = self.alpha, 2.0 / self.alpha
        c = (a * b) ** -al  # l3^alpha
        return (
            p * (a ** (al - 1.0) - c / a),
            p * (b ** (al - 1.0) - c / b),
            p * ((al - 1.0) * a ** (al - 2.0) + (al + 1.0) * c / (a * a)),
            2.0 * c / (a * b),
        )

    def l1_free(self, b):
        return b**-0.5

    def l1_free_vec(self, b):
        return b**-0.5


SHIPPED: tuple[type[Material], ...] = (Hookean, NeoHookean, MooneyRivlin, Gent, Ogden)
