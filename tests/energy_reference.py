"""Independent reference for the neo-Hookean coin pocket: the discretised energy, minimised.

This module deliberately shares no code (and no formulation) with ``ctrt_sim``. The
package solves the Euler-Lagrange ODE by shooting from the hole; here the total
potential energy itself is discretised spectrally and minimised over the nodal
values *and* the hole radius, so the boundary conditions at the hole
(``W_1 = 0`` on both sides) and at the rim (``T_r = T_ext``) are never imposed:
they come out as natural conditions of the minimisation.

Units and conventions (README, "Conventions"): lengths in coin radii; ``r`` is the radius of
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
Pi is minimised by Newton's method with a backtracking line search on Pi itself,
on a ladder of degrees (each level started from the previous one). The gradient is
analytic; the Hessian is analytic in the nodal values, and its ``r_h`` row/column is
the complex-step derivative of the analytic gradient (exact to rounding). Accuracy
is stated by refinement: the two finest levels (N = 64, 80) agree to ~1e-11.

Outputs: ``r_h``, ``R_h = R(r_h)`` and the capstan friction

    mu_c = (1/pi) ln(T_top / T_bottom),   T_top = W_1(L, L) / (4 L),
    T_bottom = W_1(l1(r_c+), L) / (4 L),  L = 1/r_c,  W_1 = l1 - l1^-3 l2^-2,

with ``l1(r_c+) = -R'(r_c+)`` from the spectral derivative of region 2 at ``r_c``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial.legendre import leggauss

# Small dense linear algebra is done with ``np.einsum`` and plain array operations, not
# BLAS/LAPACK: multithreaded BLAS on matrices this small (<= 161 x 161) spends far more
# time synchronising threads than computing, and erratically so on a busy machine.


def _mv(A, v):
    return np.einsum("ij,j->i", A, v)


def _norm(v):
    return float(np.sqrt(np.sum(v * v)))


def _cholesky_solve(H, g):
    """Solve ``H x = g`` for symmetric ``H`` by Cholesky; raises ``LinAlgError`` if ``H`` is
    not positive definite."""
    A = np.array(H, dtype=float)
    n = A.shape[0]
    for k in range(n):
        d = A[k, k]
        if not d > 0.0:
            raise np.linalg.LinAlgError("not positive definite")
        A[k, k] = math.sqrt(d)
        A[k + 1 :, k] /= A[k, k]
        c = A[k + 1 :, k]
        A[k + 1 :, k + 1 :] -= c[:, None] * c[None, :]
    y = np.array(g, dtype=float)
    for k in range(n):  # L y = g
        y[k] /= A[k, k]
        y[k + 1 :] -= A[k + 1 :, k] * y[k]
    for k in range(n - 1, -1, -1):  # L^T x = y
        y[k] = (y[k] - np.sum(A[k + 1 :, k] * y[k + 1 :])) / A[k, k]
    return y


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
        self.PD = np.einsum(
            "qk,kj->qj", self.P, self.D
        )  # exact: D R is a degree N-1 polynomial's nodal values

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


@functools.cache
def get_basis(N: int, M: int | None = None) -> ChebBasis:
    """Cached :class:`ChebBasis` (the matrices depend on ``N`` and ``M`` only)."""
    return ChebBasis(N, M)


# ----------------------------------------------------------------------------- the problem


@dataclass
class RefState:
    """A converged discrete minimiser (lengths in coin radii, tensions in T0 = 4 G h0).

    Besides the outputs it carries the diagnostics that are *not* imposed and so test
    the solution: ``l1_hole`` (both sides of the fold; should equal ``(R_h/r_h)^-1/2``,
    where ``W_1 = 0``), ``T_rim`` (should equal ``T_ext``), ``mu_c_flux`` (``T_bottom``
    from the discrete reaction ``dPi/dR(r_c) = r_c W_1`` instead of the slope) and
    ``min_hessian_eig`` (> 0: a strict local minimum).
    """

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


A_MIN = 1e-6  # iterates with a stretch below this at a quadrature point are rejected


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
        a = s * _mv(b.PD, R) / J
        lam = _mv(b.P, R) / r
        return J, r, a, lam

    def valid(self, x) -> bool:
        x = np.real(x)
        R2, R3, r_h = self.split(x)
        if not (self.r_c < r_h < self.r_m) or not np.all(np.isfinite(x)):
            return False
        for R, al, be, s in ((R2, self.r_c, r_h, -1.0), (R3, r_h, self.r_m, 1.0)):
            _, _, a, lam = self._region(R, al, be, s)
            if not (np.all(a > A_MIN) and np.all(lam > A_MIN)):
                return False
        return bool(np.isfinite(self.energy(x)))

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
        gR = _mv(bs.PD.T, s * bs.w * r * w1) + _mv(bs.P.T, bs.w * J * w2)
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

    def _region_hess(self, R, alpha, beta, s):
        """Second derivatives of one region's energy with respect to its nodal values."""
        bs = self.b
        J, r, a, lam = self._region(R, alpha, beta, s)
        ia, ib = 1.0 / a, 1.0 / lam
        w11 = 1.0 + 3.0 * ia**4 * ib**2
        w12 = 2.0 * ia**3 * ib**3
        w22 = 1.0 + 3.0 * ia**2 * ib**4
        d11 = (bs.w * r * w11 / J)[:, None]
        d12 = (s * bs.w * w12)[:, None]
        d22 = (bs.w * J * w22 / r)[:, None]
        A, B = bs.PD, bs.P
        return np.einsum("qi,qj->ij", A, d11 * A + d12 * B) + np.einsum(
            "qi,qj->ij", B, d12 * A + d22 * B
        )

    def hessian(self, x):
        """Hessian of :meth:`energy`: analytic in the nodal values; the ``r_h`` row and
        column are the complex-step derivative ``Im g(x + i h e_rh) / h`` of the analytic
        gradient (exact to rounding)."""
        N = self.N
        R2, R3, r_h = self.split(x)
        H = np.zeros((2 * N + 1, 2 * N + 1))
        H[:N, :N] += self._region_hess(R2, self.r_c, r_h, -1.0)[1:, 1:]
        H3 = self._region_hess(R3, r_h, self.r_m, 1.0)
        H3[-1, -1] -= 4.0 * self.T_ext
        H[N - 1 : 2 * N, N - 1 : 2 * N] += H3
        h = 1e-30
        xc = x.astype(complex)
        xc[2 * N] += 1j * h
        col = np.imag(self.grad(xc)[0]) / h
        H[:, 2 * N] = col
        H[2 * N, :] = col
        return H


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
    old = get_basis(N_old)
    xi_new = -np.cos(np.pi * np.arange(N_new + 1) / N_new)
    A = old.interp_matrix(xi_new)
    R2 = np.concatenate([[1.0], x[:N_old]])
    R3 = np.concatenate([x[N_old - 1 : N_old], x[N_old : 2 * N_old]])
    return np.concatenate([_mv(A, R2)[1:], _mv(A, R3)[1:], [x[2 * N_old]]])


def minimise(prob: PocketEnergy, x0, maxiter: int = 200, tol: float = 1e-13):
    """Damped Newton on ``Pi``: step ``-H^-1 g`` (the Hessian's spectrum shifted positive
    where it is not positive definite), halved until the iterate is admissible
    (``l1, l2 > A_MIN`` at every quadrature point, ``r_c < r_h < r_m``) and either ``Pi``
    decreases (Armijo) or ``|g|`` halves.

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
            dx = -_cholesky_solve(H, g)
        except np.linalg.LinAlgError:  # not convex here: shift the spectrum (modified Newton)
            lam, V = np.linalg.eigh(H)
            lam = np.maximum(lam, 0.0) + 1e-3 * lam[-1]
            dx = -V @ ((V.T @ g) / lam)
        slope = float(np.sum(g * dx))
        step = 1.0
        gn = _norm(g)
        while True:
            xn = x + step * dx
            if prob.valid(xn):
                En = prob.energy(xn)
                gnew = prob.grad(xn)[0]
                if En <= E + 1e-4 * step * slope or _norm(gnew) <= 0.5 * gn:
                    break
            step *= 0.5
            if step < 1e-12:
                raise RuntimeError("line search failed")
        x, E, g = xn, En, gnew
        if np.max(np.abs(step * dx)) < tol:
            return x, it
    raise RuntimeError(f"Newton did not converge in {maxiter} iterations")


def solve(
    r_c: float,
    T_ext: float,
    r_m: float = 1.2,
    N: int = 24,
    x0=None,
    M: int | None = None,
    spectrum: bool = True,
) -> RefState:
    """Minimise the degree-``N`` discrete ``Pi`` (from ``x0`` or :func:`initial_guess`).

    ``spectrum``: compute the smallest Hessian eigenvalue at the minimiser (else nan).
    """
    basis = get_basis(N, M)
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
    if not (T_bot > 0.0 and T_bot_flux > 0.0):
        raise RuntimeError("converged to a state with no tension under the coin edge")
    a_h2 = -(basis.D[-1] @ R2) / J2
    a_h3 = (basis.D[0] @ R3) / (0.5 * (r_m - r_h))
    a_m = (basis.D[-1] @ R3) / (0.5 * (r_m - r_h))
    b_m = R3[-1] / r_m
    eig_min = float(np.linalg.eigvalsh(prob.hessian(x))[0]) if spectrum else math.nan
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
        grad_norm=_norm(g),
        min_hessian_eig=eig_min,
        l1_hole=(float(a_h2), float(a_h3)),
        T_rim=float(W1(a_m, b_m) / (4.0 * b_m)),
        mu_c_flux=math.log(T_top / T_bot_flux) / math.pi,
        x=x,
    )


DEFAULT_LEVELS = (16, 24, 32, 48, 64, 80)


def solve_refined(
    r_c: float, T_ext: float, r_m: float = 1.2, levels=DEFAULT_LEVELS, r_h_guess=None
) -> list[RefState]:
    """Solve on a sequence of degrees ``levels``, each started from the previous solution.

    The coarsest level starts from :func:`initial_guess`; should Newton fail from there
    (close to ``T_max`` the fold is thin and far from the guess), it is reached by
    continuation in ``T_ext`` from the rest state. Returns the states, coarsest first.
    """
    N0 = levels[0]
    try:
        first = solve(
            r_c, T_ext, r_m, N0, x0=initial_guess(r_c, r_m, N0, r_h_guess), spectrum=False
        )
    except (RuntimeError, ValueError):
        x = initial_guess(r_c, r_m, N0, r_h_guess)
        for T in np.linspace(0.0, T_ext, 21):
            first = solve(r_c, float(T), r_m, N0, x0=x, spectrum=False)
            x = first.x
    out = [first]
    for k in range(1, len(levels)):
        x = prolong(out[-1].x, levels[k - 1], levels[k])
        last = k == len(levels) - 1
        out.append(solve(r_c, T_ext, r_m, levels[k], x0=x, spectrum=last))
    return out


def reference(r_c: float, T_ext: float, r_m: float = 1.2, levels=DEFAULT_LEVELS, r_h_guess=None):
    """``(finest state, error estimate)``; the estimate is the largest relative change of
    ``r_h``, ``R_h``, ``mu_c`` between the two finest levels."""
    states = solve_refined(r_c, T_ext, r_m, levels, r_h_guess)
    a, b = states[-2], states[-1]
    err = max(abs(getattr(b, k) - getattr(a, k)) / abs(getattr(b, k)) for k in QUANTITIES)
    return b, err


QUANTITIES = ("r_h", "R_h", "mu_c")


if __name__ == "__main__":  # convergence table: python tests/energy_reference.py
    for rc, T in [(0.5, 0.0), (0.5, 0.1), (0.2, 0.0), (0.2, 0.15), (0.35, 0.08)]:
        for st in solve_refined(rc, T):
            print(
                f"r_c={rc:<5g} T_ext={T:<5g} N={st.N:<3d} r_h={st.r_h:.15f} "
                f"R_h={st.R_h:.15f} mu_c={st.mu_c:.15f} mu_c(flux)={st.mu_c_flux:.15f} "
                f"T_rim-T_ext={st.T_rim - T:+.1e} newton={st.iterations}"
            )
