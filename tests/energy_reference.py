"""Independent reference for the neo-Hookean coin pocket: the discretised energy, minimised.

This module deliberately shares no code (and no formulation) with ``ctrt_sim``. The
package solves the Euler-Lagrange ODE by shooting from the hole; here the total
potential energy itself is discretised spectrally and minimised over the nodal
values *and* the hole radius, so the boundary conditions at the hole
(``W_1 = 0`` on both sides) and at the rim (``T_r = T_ext``) are never imposed:
they come out as natural conditions of the minimisation.

Units and conventions (DESIGN.md 1-2): lengths in coin radii; ``r`` is the radius of
a material point in the flat sheet, ``R(r)`` its deformed radius; stretches
``l1 = |R'|``, ``l2 = R/r``; the neo-Hookean energy density in units of the shear
modulus G is

    W(l1, l2) = (1/2) (l1^2 + l2^2 + l1^-2 l2^-2 - 3);

tensions are per deformed length in units of T0 = 4 G h0.

The potential (divided by 2 pi G h0; region 1, ``R = r/r_c`` on the coin, is a
constant and is left out) is

    Pi[R, r_h] = int_{r_c}^{r_h} W(-R', R/r) r dr + int_{r_h}^{r_m} W(R', R/r) r dr
                 - 2 T_ext R(r_m)^2,

with ``R(r_c) = 1`` and ``R`` continuous at the fold ``r_h``. (The load term is the
work of a tension ``T_ext`` per deformed length on the rim circle ``2 pi R(r_m)``; its
stationarity gives ``T_ext = W_1 / (4 l2)`` at ``r_m``.)

Discretisation: each region is mapped onto ``xi in [-1, 1]`` and ``R`` is a degree-N
polynomial through the Chebyshev-Gauss-Lobatto nodes; the energy integrals use
``M`` Gauss-Legendre points. Because the sign of ``R'`` is fixed in each region
(``s = -1`` in region 2, ``s = +1`` in region 3) the integrand is analytic on each
closed interval and the discrete answer converges exponentially in ``N``. Unknowns:
the nodal values (except ``R(r_c) = 1``; the fold node is shared) and ``r_h``.
Pi is minimised by Newton's method with a backtracking line search on Pi itself;
the gradient is analytic and the Hessian is the complex-step derivative of the
analytic gradient (exact to rounding).

Outputs: ``r_h``, ``R_h = R(r_h)`` and the capstan friction

    mu_c = (1/pi) ln(T_top / T_bottom),   T_top = W_1(L, L) / (4 L),
    T_bottom = W_1(l1(r_c+), L) / (4 L),  L = 1/r_c,  W_1 = l1 - l1^-3 l2^-2,

with ``l1(r_c+) = -R'(r_c+)`` from the spectral derivative of region 2 at ``r_c``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial.legendre import leggauss

# ----------------------------------------------------------------------------- material


def W(a, b):  # noqa: N802 (paper's symbol)
    """Neo-Hookean energy density (units of G): ``(a^2 + b^2 + a^-2 b^-2 - 3) / 2``."""
    return 0.5 * (a * a + b * b + 1.0 / (a * a * b * b) - 3.0)


def W1(a, b):  # noqa: N802
    """``dW/dl1 = l1 - l1^-3 l2^-2`` (units of G)."""
    return a - 1.0 / (a * a * a * b * b)


def W2(a, b):  # noqa: N802
    """``dW/dl2 = l2 - l1^-2 l2^-3`` (units of G)."""
    return b - 1.0 / (a * a * b * b * b)


# ----------------------------------------------------------------------------- spectral basis


class ChebBasis:
    """Degree-``N`` polynomials on ``[-1, 1]`` through the Chebyshev-Gauss-Lobatto nodes
    ``xi_j = -cos(pi j / N)`` (increasing), with ``M`` Gauss-Legendre quadrature points.

    ``P`` maps nodal values to values at the quadrature points, ``PD`` to derivatives
    there (``d/dxi``), ``D`` is the nodal differentiation matrix.
    """

    def __init__(self, N: int, M: int | None = None):
        if N < 2:
            raise ValueError("N must be >= 2")
        self.N = N
        self.M = M if M is not None else 2 * N + 2
        j = np.arange(N + 1)
        self.xi = -np.cos(np.pi * j / N)
        self.bw = (-1.0) ** j * np.where((j == 0) | (j == N), 0.5, 1.0)  # barycentric weights
        self.D = self._diff_matrix()
        self.t, self.w = leggauss(self.M)
        self.P = self.interp_matrix(self.t)
        self.PD = self.P @ self.D  # exact: D R is a degree N-1 polynomial's nodal values

    def _diff_matrix(self):
        x, c = self.xi, self.bw
        dx = x[:, None] - x[None, :]
        np.fill_diagonal(dx, 1.0)
        D = (c[None, :] / c[:, None]) / dx
        np.fill_diagonal(D, 0.0)
        np.fill_diagonal(D, -D.sum(axis=1))  # negative-sum trick (rows annihilate constants)
        return D

    def interp_matrix(self, t):
        """Barycentric interpolation from the nodes to points ``t`` in ``[-1, 1]``."""
        t = np.asarray(t, dtype=float)
        diff = t[:, None] - self.xi[None, :]
        hit = diff == 0.0
        diff[hit] = 1.0
        A = self.bw[None, :] / diff
        A /= A.sum(axis=1, keepdims=True)
        rows = hit.any(axis=1)
        A[rows] = hit[rows].astype(float)
        return A


# ----------------------------------------------------------------------------- the problem


@dataclass
class RefState:
    """A converged discrete minimiser (lengths in coin radii, tensions in T0)."""

    r_c: float
    T_ext: float
    r_m: float
    N: int
    r_h: float
    R_h: float
    T_top: float
    T_bottom: float
    mu_c: float
    energy: float  # Pi, units of 2 pi G h0 (coin radius^2)
    iterations: int
    grad_norm: float
    min_hessian_eig: float  # > 0: a strict local minimum of the discrete Pi
    l1_hole: tuple  # (region 2, region 3) radial stretch at the fold
    T_rim: float  # W_1/(4 l2) at r_m from the discrete solution (natural BC)
    mu_c_flux: float  # mu_c with T_bottom from the discrete reaction dPi/dR(r_c)
    x: np.ndarray = field(repr=False)


class PocketEnergy:
    """Discrete ``Pi`` as a function of ``x = [R2[1:], R3[1:], r_h]``.

    ``R2`` are region-2 nodal values on ``[r_c, r_h]`` (``R2[0] = R(r_c) = 1`` is fixed,
    ``R2[N] = R_h``), ``R3`` region-3 values on ``[r_h, r_m]`` with ``R3[0] = R2[N]``.
    """

    def __init__(self, r_c: float, T_ext: float, r_m: float, basis: ChebBasis):
        self.r_c, self.T_ext, self.r_m, self.b = float(r_c), float(T_ext), float(r_m), basis
        self.N = basis.N

    def split(self, x):
        N = self.N
        R2 = np.concatenate([np.ones(1, dtype=x.dtype), x[:N]])
        R3 = np.concatenate([x[N - 1 : N], x[N : 2 * N]])
        return R2, R3, x[2 * N]

    def _region(self, R, alpha, beta, s):
        b = self.b
        J = 0.5 * (beta - alpha)
        r = alpha + J * (1.0 + b.t)
        a = s * (b.PD @ R) / J
        lam = (b.P @ R) / r
        return J, r, a, lam

    def valid(self, x) -> bool:
        x = np.real(x)
        R2, R3, r_h = self.split(x)
        if not (self.r_c < r_h < self.r_m) or not np.all(np.isfinite(x)):
            return False
        for R, al, be, s in ((R2, self.r_c, r_h, -1.0), (R3, r_h, self.r_m, 1.0)):
            _, _, a, lam = self._region(R, al, be, s)
            if not (np.all(a > 0.0) and np.all(lam > 0.0)):
                return False
        return True

    def energy(self, x):
        R2, R3, r_h = self.split(x)
        E = -2.0 * self.T_ext * R3[-1] ** 2
        for R, al, be, s in ((R2, self.r_c, r_h, -1.0), (R3, r_h, self.r_m, 1.0)):
            J, r, a, lam = self._region(R, al, be, s)
            E = E + J * np.sum(self.b.w * r * W(a, lam))
        return E

    def _region_grad(self, R, alpha, beta, s, dalpha, dbeta):
        bs = self.b
        J, r, a, lam = self._region(R, alpha, beta, s)
        w1, w2, ww = W1(a, lam), W2(a, lam), W(a, lam)
        gR = bs.PD.T @ (s * bs.w * r * w1) + bs.P.T @ (bs.w * J * w2)
        dJ = 0.5 * (dbeta - dalpha)
        dr = dalpha + dJ * (1.0 + bs.t)
        da = -a * dJ / J
        dlam = -lam * dr / r
        grh = dJ * np.sum(bs.w * r * ww) + J * np.sum(bs.w * (dr * ww + r * (w1 * da + w2 * dlam)))
        return gR, grh

    def grad(self, x):
        """Analytic gradient of :meth:`energy` (complex-analytic, for the complex step)."""
        N = self.N
        R2, R3, r_h = self.split(x)
        g2, h2 = self._region_grad(R2, self.r_c, r_h, -1.0, 0.0, 1.0)
        g3, h3 = self._region_grad(R3, r_h, self.r_m, 1.0, 1.0, 0.0)
        g3 = g3.copy()
        g3[-1] = g3[-1] - 4.0 * self.T_ext * R3[-1]
        g = np.empty(2 * N + 1, dtype=np.result_type(x, g2))
        g[:N] = g2[1:]
        g[N - 1] += g3[0]
        g[N : 2 * N] = g3[1:]
        g[2 * N] = h2 + h3
        return g, g2[0]

    def hessian(self, x):
        """Complex-step derivative of the analytic gradient: ``H[:, k] = Im g(x + i h e_k) / h``."""
        n = x.size
        H = np.empty((n, n))
        h = 1e-30
        xc = x.astype(complex)
        for k in range(n):
            xc[k] += 1j * h
            H[:, k] = np.imag(self.grad(xc)[0]) / h
            xc[k] = x[k]
        return 0.5 * (H + H.T)


def initial_guess(r_c: float, r_m: float, N: int, r_h: float | None = None):
    """``R`` linear in each region: region 2 from 1 down to ``R_h = r_h``, region 3 ``R = r``.

    The default hole ``r_h = r_c + (min(1, r_m) - r_c) / 2`` (0.75 at ``r_c = 0.5``).
    """
    if r_h is None:
        r_h = r_c + 0.5 * (min(1.0, r_m) - r_c)
    xi = -np.cos(np.pi * np.arange(N + 1) / N)
    R2 = 1.0 + (r_h - 1.0) * 0.5 * (1.0 + xi)
    R3 = r_h + (r_m - r_h) * 0.5 * (1.0 + xi)
    return np.concatenate([R2[1:], R3[1:], [r_h]])


def prolong(x, N_old: int, N_new: int):
    """Interpolate a solution vector from degree ``N_old`` to ``N_new`` (same ``r_h``)."""
    old = ChebBasis(N_old, 4)
    xi_new = -np.cos(np.pi * np.arange(N_new + 1) / N_new)
    A = old.interp_matrix(xi_new)
    R2 = np.concatenate([[1.0], x[:N_old]])
    R3 = np.concatenate([x[N_old - 1 : N_old], x[N_old : 2 * N_old]])
    return np.concatenate([(A @ R2)[1:], (A @ R3)[1:], [x[2 * N_old]]])


def minimise(prob: PocketEnergy, x0, maxiter: int = 100, tol: float = 1e-14):
    """Damped Newton on ``Pi``: step ``-H^-1 g`` (a steepest-descent step if ``H`` is not
    positive definite), halved until the iterate is admissible (``l1, l2 > 0``,
    ``r_c < r_h < r_m``) and ``Pi`` decreases (Armijo), or ``|g|`` halves.

    Returns ``(x, iterations)``; stops when the Newton step is below ``tol`` (max norm).
    """
    x = np.array(x0, dtype=float)
    if not prob.valid(x):
        raise ValueError("initial guess is not admissible")
    E = prob.energy(x)
    g = prob.grad(x)[0]
    for it in range(1, maxiter + 1):
        H = prob.hessian(x)
        try:
            np.linalg.cholesky(H)
            dx = -np.linalg.solve(H, g)
        except np.linalg.LinAlgError:
            dx = -g / max(np.linalg.norm(g), 1e-300) * 0.1
        slope = float(g @ dx)
        step = 1.0
        gn = np.linalg.norm(g)
        while True:
            xn = x + step * dx
            if prob.valid(xn):
                En = prob.energy(xn)
                gnew = prob.grad(xn)[0]
                if En <= E + 1e-4 * step * slope or np.linalg.norm(gnew) <= 0.5 * gn:
                    break
            step *= 0.5
            if step < 1e-12:
                raise RuntimeError("line search failed")
        x, E, g = xn, En, gnew
        if np.max(np.abs(step * dx)) < tol:
            return x, it
    raise RuntimeError(f"Newton did not converge in {maxiter} iterations")


def solve(
    r_c: float, T_ext: float, r_m: float = 1.2, N: int = 24, x0=None, M: int | None = None
) -> RefState:
    """Minimise the degree-``N`` discrete ``Pi`` (from ``x0`` or :func:`initial_guess`)."""
    basis = ChebBasis(N, M)
    prob = PocketEnergy(r_c, T_ext, r_m, basis)
    if x0 is None:
        x0 = initial_guess(r_c, r_m, N)
    x, it = minimise(prob, x0)
    R2, R3, r_h = prob.split(x)
    g, g_c = prob.grad(x)
    L = 1.0 / r_c
    J2 = 0.5 * (r_h - r_c)
    a_c = -(basis.D[0] @ R2) / J2  # l1(r_c+) = -R'(r_c+)
    T_top = W1(L, L) / (4.0 * L)
    T_bot = W1(a_c, L) / (4.0 * L)
    # variational reaction at the fixed node: dPi/dR(r_c) = r_c W_1(l1(r_c+), L)
    T_bot_flux = g_c / r_c / (4.0 * L)
    a_h2 = -(basis.D[-1] @ R2) / J2
    a_h3 = (basis.D[0] @ R3) / (0.5 * (r_m - r_h))
    a_m = (basis.D[-1] @ R3) / (0.5 * (r_m - r_h))
    b_m = R3[-1] / r_m
    eig = np.linalg.eigvalsh(prob.hessian(x))
    return RefState(
        r_c=r_c,
        T_ext=T_ext,
        r_m=r_m,
        N=N,
        r_h=float(r_h),
        R_h=float(R2[-1]),
        T_top=float(T_top),
        T_bottom=float(T_bot),
        mu_c=math.log(T_top / T_bot) / math.pi,
        energy=float(prob.energy(x)),
        iterations=it,
        grad_norm=float(np.linalg.norm(g)),
        min_hessian_eig=float(eig[0]),
        l1_hole=(float(a_h2), float(a_h3)),
        T_rim=float(W1(a_m, b_m) / (4.0 * b_m)),
        mu_c_flux=math.log(T_top / T_bot_flux) / math.pi,
        x=x,
    )


DEFAULT_LEVELS = (8, 12, 16, 24, 32, 40)


def solve_refined(
    r_c: float, T_ext: float, r_m: float = 1.2, levels=DEFAULT_LEVELS
) -> list[RefState]:
    """Solve on a sequence of degrees ``levels``, each started from the previous solution.

    Returns the states, coarsest first; the last two give the convergence estimate.
    """
    out = []
    x = None
    for k, N in enumerate(levels):
        if k > 0:
            x = prolong(out[-1].x, levels[k - 1], N)
        out.append(solve(r_c, T_ext, r_m, N, x0=x))
    return out


def reference(r_c: float, T_ext: float, r_m: float = 1.2, levels=DEFAULT_LEVELS):
    """``(finest state, error estimate)``; the estimate is the largest relative change of
    ``r_h``, ``R_h``, ``mu_c`` between the two finest levels."""
    states = solve_refined(r_c, T_ext, r_m, levels)
    a, b = states[-2], states[-1]
    err = max(abs(getattr(b, k) - getattr(a, k)) / abs(getattr(b, k)) for k in QUANTITIES)
    return b, err


QUANTITIES = ("r_h", "R_h", "mu_c")
