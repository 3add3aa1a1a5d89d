"""The equilibrium state of the coin pocket and its profile over the three regions.

Units: lengths in coin radii ``R_c``, tensions per deformed length in
``T0 = 4 G h0`` (paper Sect. 2.1.1). A state is made by a solver (see
:mod:`ctrt_sim.model.equilibrium`), which it keeps, so that its profile and
rim radius are computed the same way it was solved.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import capstan
from .material import Material


@dataclass(frozen=True)
class Profile:
    """Arrays over all three regions, ordered by material radius ``r``.

    Attributes
    ----------
    r : ndarray
        Undeformed (material) radius, coin radii.
    R : ndarray
        Deformed radius ``R(r)``, coin radii.
    T_r, T_phi : ndarray
        Radial and hoop tension magnitudes, T0 units (paper Eqs. 9, 10, 23, 24).
    thickness : ndarray
        ``h/h0 = 1/(l1 l2)`` (paper Eq. 11).
    region : ndarray
        1 (on the coin), 2 (folded under it), 3 (out to the rim).
    """

    r: object
    R: object
    T_r: object
    T_phi: object
    thickness: object
    region: object


@dataclass(frozen=True)
class Equilibrium:
    """One equilibrium state (units: coin radii and T0 = 4 G h0).

    Attributes
    ----------
    r_c : float
        Material radius on the coin's edge (``1/r_c`` is the stretch on top).
    r_h, R_h : float
        Material and deformed radius of the hole (the pocket's mouth).
    T_ext : float
        Edge tension at ``r_m`` (T0).
    T_top, T_bottom : float
        Radial tension on top of and under the coin's edge (T0).
    mu_c : float
        Friction the pocket needs, ``ln(T_top/T_bottom)/pi`` (Eqs. 18, 25).
    valid : bool
        False when the state is not physically realizable; ``reason`` says why.
    reason : str or None
        Why the state is not valid (for example a Hookean fold with ``R' >= 0``).
    material : Material
        The sheet's material.
    r_m : float
        Material radius of the held edge.
    rtol : float
        Relative tolerance the state was solved to.
    q : float
        ``R_h / r_h``, the hoop stretch at the hole.
    """

    r_c: float
    r_h: float
    R_h: float
    T_ext: float
    T_top: float
    T_bottom: float
    mu_c: float
    valid: bool
    reason: str | None
    material: Material = field(repr=False)
    r_m: float = 1.2
    rtol: float = 1e-8
    q: float = field(default=math.nan, repr=False)
    solver: object = field(default=None, repr=False, compare=False)

    def __str__(self) -> str:
        flag = "valid" if self.valid else f"NOT VALID ({self.reason})"
        return (
            f"Equilibrium[{self.material!r}, r_m={self.r_m:g}] r_c={self.r_c:.6g} "
            f"T_ext={self.T_ext:.6g} T0 -> r_h={self.r_h:.6g} R_h={self.R_h:.6g} "
            f"T_top={self.T_top:.6g} T_bottom={self.T_bottom:.6g} mu_c={self.mu_c:.6g} [{flag}]"
        )

    def rim_radius(self) -> float:
        """Deformed radius ``R(r_m)`` of the held edge, in coin radii."""
        return self.solver.rim_radius(self)

    def profile(self, n: int = 200) -> Profile:
        """``R(r)``, tensions and thickness on ``n`` points per region.

        Parameters
        ----------
        n : int
            Points per region (>= 2).

        Returns
        -------
        Profile
        """
        import numpy as np

        from ..errors import InputError

        if isinstance(n, bool) or int(n) != n or n < 2:
            raise InputError(f"n = {n!r}: must be an integer >= 2", key="n")
        r, l1, l2, region = self.solver.stretches(self, int(n))
        mat = self.material
        T_r = np.array([mat.T_radial(a, b) for a, b in zip(l1, l2, strict=True)])
        T_phi = np.array([mat.T_hoop(a, b) for a, b in zip(l1, l2, strict=True)])
        return Profile(r, l2 * r, np.abs(T_r), np.abs(T_phi), 1.0 / (l1 * l2), region)


def make_state(solver, mat, r_c, r_h, R_h, T_ext, T_top, T_bottom, r_m, rtol, reason=None):
    """An :class:`Equilibrium` with ``mu_c`` from the capstan law and the common checks.

    ``reason`` (a model-specific flaw found by the solver) wins; otherwise a
    non-tensile bottom, a top beyond the material's limit or a compressive rim
    (``T_ext < 0``) make the state invalid.

    Parameters
    ----------
    solver : object
        The solver that made the state (kept for its profile).
    mat : Material
        The sheet's material.
    r_c, r_h, R_h : float
        Material radii of the coin's edge and of the hole, and the hole's deformed radius.
    T_ext, T_top, T_bottom : float
        Edge tension and the tensions on top of and under the coin's edge (T0).
    r_m, rtol : float
        The held edge and the tolerance solved to.
    reason : str, optional
        A flaw found by the solver.

    Returns
    -------
    Equilibrium
    """
    if reason is None:
        if not (math.isfinite(T_top) and T_top > 0):
            reason = "the stretch on top of the coin is beyond the material's limit"
        elif not T_bottom > 0.0:
            reason = "radial tension under the coin edge is not tensile"
        elif T_ext < -1e-12 * T_top:  # below rounding: a rest state is not "compressed"
            reason = f"T_ext = {T_ext:.6g} < 0: the rim would push the sheet inward (compression)"
    mu = capstan.mu_c(T_top, T_bottom) if math.isfinite(T_top) else math.inf
    return Equilibrium(
        r_c,
        r_h,
        R_h,
        T_ext,
        T_top,
        T_bottom,
        mu,
        reason is None,
        reason,
        mat,
        r_m,
        rtol,
        R_h / r_h,
        solver,
    )
