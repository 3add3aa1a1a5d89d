"""Incompressible membrane strain energies ``W(l1, l2)`` and their derivatives.

Units: ``W`` is per unit undeformed volume in units of the small-strain shear
modulus ``G`` (so every model here has ``G = 1``), and tensions come out in
``T0 = 4 G h0``. ``l1`` is the radial stretch ``|R'|``, ``l2`` the hoop stretch
``R/r``; the thickness stretch is ``l3 = 1/(l1 l2)``.

A material is a small object giving ``W`` and ``W_1, W_2, W_11, W_12``
(``W_i = dW/dl_i``). Models written through the invariants
``I1 = l1^2 + l2^2 + l3^2`` and ``I2 = l1^-2 + l2^-2 + l3^-2`` only need
``psi(I1, I2)`` and its first and second derivatives (:class:`InvariantMaterial`).
Adding a model means adding one such class and registering its name.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import InputError

L1_LO, L1_HI = 1e-6, 1e6  # the bracket of the tension-free radial stretch
L1_ITER = 100  # safeguarded Newton steps at most
L1_RTOL = 1e-15  # ... until a step is this small, relative


def _l1_free_newton(derivs, b):
    """``W_1(a, b) = 0`` for an array ``b`` (see :meth:`Material.l1_free`), elementwise
    the same bracket, start and safeguarded Newton steps; ``nan`` where no root."""
    import numpy as np

    hi = np.where(b > 0, 1.0 / np.sqrt(b), 1.0)
    alive = np.ones(b.shape, bool)
    while True:  # widen the bracket until W_1(hi) >= 0 (as the scalar loop does)
        short = alive & (derivs(hi, b)[0] < 0.0)
        if not short.any():
            break
        hi = np.where(short, 2.0 * hi, hi)
        alive &= hi <= L1_HI
    lo = np.full(b.shape, L1_LO)
    alive &= ~(derivs(lo, b)[0] > 0.0)
    a = np.clip(1.0 / np.sqrt(b), lo, hi)
    idx = np.flatnonzero(alive)  # the elements still iterating
    for _ in range(L1_ITER):
        if not idx.size:
            break
        ai, bi, lo_i, hi_i = a[idx], b[idx], lo[idx], hi[idx]
        w1, _, w11, _ = derivs(ai, bi)
        up = w1 > 0
        hi_i, lo_i = np.where(up, ai, hi_i), np.where(up, lo_i, ai)
        a_new = ai - np.where(w11 > 0, w1 / w11, np.inf)
        a_new = np.where((lo_i < a_new) & (a_new < hi_i), a_new, 0.5 * (lo_i + hi_i))
        a[idx], lo[idx], hi[idx] = a_new, lo_i, hi_i
        idx = idx[np.abs(a_new - ai) > L1_RTOL * ai]
    return np.where(alive, a, np.nan)


def radial_tension(W1, l2):
    """Radial tension per deformed length in T0 from the stress ``W_1``: ``W_1 / (4 l2)``.

    (``T_r = sigma_rr h`` with ``h = h0/(l1 l2)`` and ``sigma_rr = l1 W_1`` in units of G,
    over ``T0 = 4 G h0``; paper Eqs. 9, 23.) Floats or arrays.

    Parameters
    ----------
    W1 : float or ndarray
        The stress ``dW/dl1`` (units of G).
    l2 : float or ndarray
        The hoop stretch.

    Returns
    -------
    float or ndarray
        ``T_r`` in T0.
    """
    return W1 / (4.0 * l2)


class Material:
    """Base class: an incompressible strain energy ``W(l1, l2)`` (units of G).

    ``solver`` names how the equilibrium of a sheet of this material is found:
    ``"shooting"`` (the general phase-plane shooting, any material) or
    ``"closed-form"`` (the Hookean solution of paper Eq. 8).
    """

    name = "material"
    solver = "shooting"

    def W(self, a: float, b: float) -> float:  # noqa: N802 (paper's symbol)
        raise NotImplementedError

    def derivs(self, a: float, b: float) -> tuple[float, float, float, float]:
        """Return ``(W_1, W_2, W_11, W_12)`` at ``l1 = a``, ``l2 = b``."""
        raise NotImplementedError

    def W1(self, a: float, b: float) -> float:  # noqa: N802
        return self.derivs(a, b)[0]

    def T_radial(self, a: float, b: float) -> float:  # noqa: N802
        """Radial tension per deformed length, T0 units: ``T_r = W_1 / (4 l2)``."""
        return radial_tension(self.W1(a, b), b)

    def T_hoop(self, a: float, b: float) -> float:  # noqa: N802
        """Hoop tension per deformed length, T0 units: ``T_phi = W_2 / (4 l1)``."""
        return self.derivs(a, b)[1] / (4.0 * a)

    def top_within_limit(self, r_c):
        """Whether the stretch on top of the coin, ``l1 = l2 = 1/r_c``, is within the
        material's limit (Gent locks; the others have none). Floats or arrays of ``r_c``."""
        if isinstance(r_c, float):  # the scalar path: no numpy
            W1 = self.derivs(1.0 / r_c, 1.0 / r_c)[0]
            return math.isfinite(W1) and W1 > 0
        import numpy as np

        L = 1.0 / np.asarray(r_c, dtype=float)
        with np.errstate(all="ignore"):
            W1 = np.asarray(self.derivs(L, L)[0], dtype=float) * np.ones_like(L)
        ok = np.isfinite(W1) & (W1 > 0)
        return bool(ok) if ok.ndim == 0 else ok

    def lock_r_c(self) -> float | None:
        """Smallest ``r_c`` whose stretch on the coin the material can take, or None
        when there is no limit in ``(1e-3, 1)`` (bisection to 1e-15)."""
        if self.top_within_limit(1e-3) or not self.top_within_limit(0.999):
            return None
        lo, hi = 1e-3, 0.999
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if self.top_within_limit(mid) else (mid, hi)
        return hi

    def l1_free(self, b: float) -> float:
        """Radial stretch with zero radial tension (``W_1(l1, b) = 0``) at hoop stretch b.

        This is the boundary condition at the hole (paper Table 1). Returns
        ``nan`` where no positive root exists (caller flags it). Default:
        safeguarded Newton from the neo-Hookean value ``b**-0.5``.
        """
        lo, hi = L1_LO, 1.0 / math.sqrt(b) if b > 0 else 1.0
        while self.W1(hi, b) < 0.0:
            hi *= 2.0
            if hi > L1_HI:
                return math.nan
        if self.W1(lo, b) > 0.0:
            return math.nan
        a = 1.0 / math.sqrt(b)
        a = min(max(a, lo), hi)
        for _ in range(L1_ITER):
            w1, _, w11, _ = self.derivs(a, b)
            if w1 > 0:
                hi = a
            else:
                lo = a
            step = w1 / w11 if w11 > 0 else math.inf
            a_new = a - step
            if not lo < a_new < hi:
                a_new = 0.5 * (lo + hi)
            if abs(a_new - a) <= L1_RTOL * a:
                return a_new
            a = a_new
        return a

    def l1_free_vec(self, b):
        """Array version of :meth:`l1_free` (``nan`` where no root): the same safeguarded
        Newton on all elements at once (``derivs`` must take arrays, as the batch
        solver needs anyway)."""
        import numpy as np

        b = np.asarray(b, dtype=float)
        flat = b.ravel()
        with np.errstate(all="ignore"):
            a = _l1_free_newton(self.derivs, flat)
        return a.reshape(b.shape)

    def __repr__(self) -> str:
        return self.name


class Hookean(Material):
    """Paper Eq. (5): ``W = 2[(l1-1)^2 + (l2-1)^2 + (l1-1)(l2-1)]`` (G = 1)."""

    name = "hookean"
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


class InvariantMaterial(Material):
    """A model given as ``psi(I1, I2)``; stretch derivatives follow by the chain rule.

    Subclasses implement :meth:`psi_derivs` returning
    ``(psi_1, psi_2, psi_11, psi_12, psi_22)`` (derivatives with respect to I1, I2).
    """

    def invariants(self, a, b):
        c = 1.0 / (a * a * b * b)
        return a * a + b * b + c, 1.0 / (a * a) + 1.0 / (b * b) + a * a * b * b

    def psi(self, I1, I2):  # noqa: N803
        raise NotImplementedError

    def psi_derivs(self, I1, I2):  # noqa: N803
        raise NotImplementedError

    def W(self, a, b):
        return self.psi(*self.invariants(a, b))

    def derivs(self, a, b):
        ia, ib = 1.0 / a, 1.0 / b
        ia2, ib2 = ia * ia, ib * ib
        I1 = a * a + b * b + ia2 * ib2
        I2 = ia2 + ib2 + a * a * b * b
        p1, p2, p11, p12, p22 = self.psi_derivs(I1, I2)
        # dI/da, dI/db and the mixed/second derivatives needed by the E-L equation.
        I1a = 2.0 * a - 2.0 * ia2 * ia * ib2
        I1b = 2.0 * b - 2.0 * ia2 * ib2 * ib
        I2a = -2.0 * ia2 * ia + 2.0 * a * b * b
        I2b = -2.0 * ib2 * ib + 2.0 * a * a * b
        I1aa = 2.0 + 6.0 * ia2 * ia2 * ib2
        I1ab = 4.0 * ia2 * ia * ib2 * ib
        I2aa = 6.0 * ia2 * ia2 + 2.0 * b * b
        I2ab = 4.0 * a * b
        W1 = p1 * I1a + p2 * I2a
        W2 = p1 * I1b + p2 * I2b
        W11 = p11 * I1a * I1a + 2.0 * p12 * I1a * I2a + p22 * I2a * I2a + p1 * I1aa + p2 * I2aa
        W12 = (
            p11 * I1a * I1b
            + p12 * (I1a * I2b + I2a * I1b)
            + p22 * I2a * I2b
            + p1 * I1ab
            + p2 * I2ab
        )
        return W1, W2, W11, W12


class NeoHookean(InvariantMaterial):
    """Paper Eq. (21): ``W = (1/2)(I1 - 3)`` (G = 1). Closed-form derivatives."""

    name = "neo-hookean"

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


@dataclass(frozen=True, repr=False)
class MooneyRivlin(InvariantMaterial):
    """Rivlin's Eq. (1) truncated at C10, C01: ``W = C10 (I1-3) + C01 (I2-3)``.

    Normalised to ``G = 2 (C10 + C01) = 1``; the parameter is ``C01_over_C10 >= 0``.
    """

    C01_over_C10: float = 0.1
    name = "mooney-rivlin"

    def __post_init__(self):
        k = self.C01_over_C10
        if not (isinstance(k, (int, float)) and math.isfinite(k) and k >= 0):
            raise InputError(f"C01_over_C10 = {k!r}: must be a finite number >= 0")

    def psi(self, I1, I2):
        k = self.C01_over_C10
        return ((I1 - 3.0) + k * (I2 - 3.0)) / (2.0 * (1.0 + k))

    def psi_derivs(self, I1, I2):
        k = self.C01_over_C10
        return 1.0 / (2.0 * (1.0 + k)), k / (2.0 * (1.0 + k)), 0.0, 0.0, 0.0

    def __repr__(self):
        return f"mooney-rivlin(C01_over_C10={self.C01_over_C10:g})"


@dataclass(frozen=True, repr=False)
class Gent(InvariantMaterial):
    """Gent: ``W = -(J_m/2) ln(1 - (I1-3)/J_m)`` (G = 1); locks as ``I1 -> 3 + J_m``.

    Outside the locking limit the energy is undefined: derivatives become ``nan``
    and the solver reports the state as not realizable.
    """

    J_m: float = 30.0
    name = "gent"

    def __post_init__(self):
        j = self.J_m
        if not (isinstance(j, (int, float)) and math.isfinite(j) and j > 0):
            raise InputError(f"J_m = {j!r}: must be a finite number > 0")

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

    def __repr__(self):
        return f"gent(J_m={self.J_m:g})"


MATERIALS = {
    "hookean": Hookean,
    "neo-hookean": NeoHookean,
    "mooney-rivlin": MooneyRivlin,
    "gent": Gent,
}


def get_material(material: str | Material = "neo-hookean", **params) -> Material:
    """A material object from a name and its parameters, or an object passed through.

    Parameters
    ----------
    material : str or Material
        ``hookean``, ``neo-hookean``, ``mooney-rivlin`` or ``gent``, also written with
        its parameters as ctrt-sim prints it (``"gent(J_m=20)"``), or a
        :class:`Material` (returned as it is).
    **params
        The model's parameters: ``C01_over_C10`` (Mooney-Rivlin, default 0.1),
        ``J_m`` (Gent, default 30).

    Returns
    -------
    Material

    Raises
    ------
    InputError
        An unknown name, a parameter the model does not take, or a value out of range.
    """
    if isinstance(material, Material):
        if params:
            raise InputError("material parameters given with a material object")
        return material
    if isinstance(material, str) and "(" in material:  # as printed: "gent(J_m=20)"
        from .catalog import parse_material

        material, inline = parse_material(material)
        if set(inline) & set(params):
            raise InputError(f"material {material!r}: a parameter given twice", key="material")
        params = {**inline, **params}
    key = str(material).strip().lower()
    if key not in MATERIALS:
        raise InputError(f"material = {material!r}: must be one of {', '.join(MATERIALS)}")
    cls = MATERIALS[key]
    try:
        return cls(**params)
    except TypeError:
        raise InputError(f"material {key!r} does not take parameters {sorted(params)}") from None
