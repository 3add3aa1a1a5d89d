"""Many shooting states at once: arrays of ``(r_c, T_ext)`` or ``(r_c, mu_s)`` solved
together with numpy (the ``"shooting"`` solver's array half).

Same physics and formulation as the scalar solver (phase-plane shooting from the
hole, :mod:`ctrt_sim.model.shooting`), vectorised: each region is integrated for
the whole batch at once (each element with its own step), and the hole stretch
``q`` of every element is found in the same linearising coordinates as the scalar
solver, by a batch secant from a fold family where many elements share an ``r_c``
(the stick phase of a push) and by a vectorised Illinois iteration otherwise.
Inputs arrive checked and flattened (:mod:`ctrt_sim.model.batch`).
"""

from __future__ import annotations

import math

import numpy as np

from . import shooting as sh
from ._roots import illinois
from .capstan import holds_at_rest, top_tension
from .capstan import mu_c as capstan_mu_c
from .limit_point import beyond_model, peaks_early
from .material import radial_tension

Z_FAR = math.log(1e-15)  # a fold 1e-15 from vanishing: the far end of the q bracket
FAMILY_N = 48  # states per distinct r_c of the fold family that gives first guesses...
FAMILY_MAX = 1024  # ... up to this many (at most FAMILY_SHARE of the batch): a long stick phase
FAMILY_SHARE = 0.25  # ... when the families cost at most this share of the batch
FAMILY_REACH = 1.05  # the family reaches a little past the deepest guess (p >= 1)
SECANT_PASSES = 6  # passes of the batch secant before Illinois takes the rest


def _solve_q(mat, rc, T, L, tmax, r_m, rtol):
    """``(q, tau_c, N_c)`` with ``T_ext(q) = T`` on ``[1, L]`` per element, each to its own
    tolerance ``rtol`` (an array like ``rc``).

    The root is sought in coordinates that make the function nearly straight:
    ``y = T_ext/T_max ~ 1 - (1 - x)^p`` with ``x = (q - 1)/(L - 1)``, so
    ``F = ln(1 - y) - ln(1 - T/T_max)`` is close to linear in ``z = ln(1 - x)``.
    Where many elements share an ``r_c`` (a push at frozen ``r_c``), a secant from
    first guesses read off a fold family (:func:`_family_guess`) settles most of them
    in two or three passes; the rest, or every element otherwise, by Illinois on
    the whole bracket: ``F(0) = -ln(1 - T/T_max) > 0`` is exact, the far end
    ``z = ln(1e-15)`` starts from the ``p = 2`` model.
    """
    lyt = np.log1p(-T / tmax)
    q, tau_c, N_c, last_T = (np.full_like(rc, np.nan) for _ in range(4))

    def F(z, idx):
        x = 1.0 - np.expm1(z) * (L[idx] - 1.0)
        tau, N = sh.region2_batch(mat, x, L[idx], rtol[idx])
        r_h = rc[idx] * np.exp(tau)
        a_m, b_m = sh.region3_batch(mat, x, np.log(r_m / r_h), rtol[idx])
        Tx = mat.T_radial(a_m, b_m)
        q[idx], tau_c[idx], N_c[idx], last_T[idx] = x, tau, N, Tx
        return np.log1p(-np.minimum(Tx / tmax[idx], 1.0 - 1e-16)) - lyt[idx]

    def converged(idx, z, fz, a, b):
        tol = 1e-3 * rtol[idx]
        close = np.abs(last_T[idx] - T[idx]) <= tol * np.maximum(T[idx], 1e-300)
        return close | (np.abs(b - a) <= tol * np.abs(z))

    todo = np.arange(rc.size)
    guess = _family_guess(mat, rc, L, tmax, lyt, r_m, rtol)
    if guess is not None:
        todo = _secant(F, converged, *guess)
    if todo.size:
        zs = illinois(
            lambda z, i: F(z, todo[i]),
            np.full(todo.size, Z_FAR),
            np.zeros(todo.size),
            2.0 * Z_FAR - lyt[todo],
            -lyt[todo],
            lambda i, z, fz, a, b: converged(todo[i], z, fz, a, b),
            60,
        )
        del zs
    return q, tau_c, N_c


def _family_guess(mat, rc, L, tmax, lyt, r_m, rtol):
    """First guesses ``z`` and slopes ``dF/dz`` per element, read off a fold family per
    distinct ``r_c`` (``F`` is nearly linear in ``z``, so linear interpolation of ``z``
    against ``ln(1 - T_ext/T_max)`` is close), each family at the tightest tolerance
    of its elements; None when families of ``FAMILY_N`` states would cost more than
    ``FAMILY_SHARE`` of the batch. A family has as many states as that share allows,
    up to ``FAMILY_MAX``: the closer the guesses, the fewer secant passes over the
    whole batch (a 28,000-state stick phase: two and a small third, against three and
    a third of a third with 48)."""
    uniq, first, inv = np.unique(rc, return_index=True, return_inverse=True)
    inv = inv.ravel()
    if uniq.size * FAMILY_N > FAMILY_SHARE * rc.size:
        return None
    n = min(FAMILY_MAX, int(FAMILY_SHARE * rc.size / uniq.size))  # >= FAMILY_N
    z_lo = np.zeros(uniq.size)
    np.minimum.at(z_lo, inv, lyt)  # the deepest ln(1 - T/T_max) of each r_c
    rtol_u = np.full(uniq.size, np.inf)
    np.minimum.at(rtol_u, inv, rtol)
    rtol_f = np.repeat(rtol_u, n)
    # from the deepest guess (p >= 1: z >= ln(1 - T/T_max)) up to rest, z = 0
    grid = (FAMILY_REACH * z_lo)[:, None] * np.linspace(1.0, 0.0, n)[None, :]
    rc_f, tmax_f = np.repeat(uniq, n), np.repeat(tmax[first], n)
    x = 1.0 - np.expm1(grid.ravel()) * (1.0 / rc_f - 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        tau, _ = sh.region2_batch(mat, x, 1.0 / rc_f, rtol_f)
        a_m, b_m = sh.region3_batch(mat, x, np.log(r_m / (rc_f * np.exp(tau))), rtol_f)
        Tf = mat.T_radial(a_m, b_m)
    Y = np.log1p(-np.minimum(Tf / tmax_f, 1.0 - 1e-16)).reshape(uniq.size, n)
    z0, slope = np.full(rc.size, np.nan), np.full(rc.size, np.nan)
    for k in range(uniq.size):  # along the grid z rises to 0 and so does Y
        Yk, zk = Y[k], grid[k]
        good = np.isfinite(Yk)
        if good.sum() < 3 or np.any(np.diff(Yk[good]) <= 0):
            continue
        sel = inv == k
        z0[sel] = np.interp(lyt[sel], Yk[good], zk[good])
        slope[sel] = np.interp(z0[sel], zk[good], np.gradient(Yk[good], zk[good]))
    return z0, slope


def _secant(F, converged, z0, slope):
    """A batch secant from ``z0`` with first slopes ``slope``; returns the indices of
    the elements it did not settle within ``SECANT_PASSES``."""
    idx = np.flatnonzero(np.isfinite(z0) & np.isfinite(slope) & (slope > 0))
    rest = np.setdiff1d(np.arange(z0.size), idx)
    z, s = z0[idx], slope[idx]
    z_prev = f_prev = None
    for _ in range(SECANT_PASSES):
        if not idx.size:
            break
        f = F(z, idx)
        if z_prev is not None:
            dz = z - z_prev
            s = np.where((dz != 0) & (f != f_prev), (f - f_prev) / np.where(dz != 0, dz, 1.0), s)
        step = f / s
        done = converged(idx, z, f, z - step, z) | ~np.isfinite(f)
        keep = ~done
        z_prev, f_prev = z[keep], f[keep]
        z, s, idx = np.clip((z - step)[keep], Z_FAR, -1e-300), s[keep], idx[keep]
    return np.concatenate([rest, idx]).astype(int)


def equilibrium_batch(mat, rc, T, r_m, rtol):
    """Arrays ``r_c, T_ext, r_h, R_h, T_top, T_bottom, mu_c, T_max, valid`` (flat)."""
    L = 1.0 / rc
    W1_top = mat.derivs(L, L)[0]
    top_ok = mat.top_within_limit(rc)
    tmax = np.full_like(rc, np.nan)
    if top_ok.any():  # T_max depends on r_c alone: once per distinct r_c
        uniq, inv = np.unique(rc[top_ok], return_inverse=True)
        a_m, b_m = sh.region3_batch(mat, 1.0 / uniq, np.log(r_m / uniq), rtol)
        tmax[top_ok] = mat.T_radial(a_m, b_m)[inv.ravel()]
    ok = top_ok & (T < tmax)
    q = np.where(T == 0, 1.0, np.nan)
    tau_c = np.full_like(rc, np.nan)
    N_c = np.full_like(rc, np.nan)
    # near T_max mu_c ~ -ln(1/r_c - q)/pi amplifies errors in q by ~T_max/(T_max - T):
    # those elements get a tighter tolerance (powers of ten), all in one solve
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.clip(3.0 * (tmax - T) / tmax, 1e-4, 1.0)
    bucket = np.floor(np.log10(np.where(np.isfinite(scale), scale, 1.0)))
    run = np.flatnonzero(ok & (T > 0))
    if run.size:
        rt = np.array([rtol * 10.0**b for b in range(-4, 1)])[bucket[run].astype(int) + 4]
        q[run], tau_c[run], N_c[run] = _solve_q(mat, rc[run], T[run], L[run], tmax[run], r_m, rt)
    rest = ok & (T == 0)
    if rest.any():
        tau_c[rest], N_c[rest] = sh.region2_batch(mat, np.ones(rest.sum()), L[rest], rtol)
    r_h = rc * np.exp(tau_c)
    mu = capstan_mu_c(W1_top, N_c)
    valid = ok & np.isfinite(mu) & (N_c > 0) & (r_h < r_m)
    # a limit point: T_max is not the fold end's; the states below that are still right
    tmax = np.where(peaks_early(mat, rc, r_m), np.nan, tmax)
    nan = np.nan
    return dict(
        r_c=rc,
        T_ext=T,
        r_h=np.where(valid, r_h, nan),
        R_h=np.where(valid, q * r_h, nan),
        T_top=top_tension(mat, rc),
        T_bottom=np.where(valid, radial_tension(N_c, L), nan),
        mu_c=np.where(valid, mu, nan),
        T_max=tmax,
        valid=valid,
    )


def release_batch(mat, rc, mu, r_m, rtol):
    """Arrays ``r_c, mu_s, T_release, mu_rest, holds, r_h, R_h`` (flat).

    ``mu_c`` depends on region 2 alone, so the root ``mu_c(q) = mu_s`` is found
    with region-2 integrations only, in ``u = ln(1/r_c - q)`` where ``mu_c`` is
    close to linear; one region-3 integration then gives ``T_ext``.
    """
    L = 1.0 / rc
    W1_top = mat.derivs(L, L)[0]

    def mu_of(u, idx):
        _, N = sh.region2_batch(mat, L[idx] - np.exp(u), L[idx], rtol)
        return capstan_mu_c(W1_top[idx], N)

    u_hi = np.log(L - 1.0)
    mu_rest = np.full_like(rc, np.nan)
    top_ok = np.flatnonzero(~beyond_model(mat, rc, r_m))  # beyond the model: no pocket
    if top_ok.size:  # at rest (q = 1) mu_c depends on r_c alone: once per distinct r_c
        first, inv = np.unique(rc[top_ok], return_index=True, return_inverse=True)[1:]
        mu_rest[top_ok] = mu_of(u_hi[top_ok[first]], top_ok[first])[inv.ravel()]
    holds = holds_at_rest(mu_rest, mu)
    # bracket: mu_c ~ -(u)/pi + c near the corner, so step u down until mu_c > mu_s
    u_lo = u_hi - 5.0
    f_lo = np.full_like(rc, np.nan)
    h0 = np.flatnonzero(holds)
    if h0.size:
        f_lo[h0] = mu_of(u_lo[h0], h0) - mu[h0]
    for _ in range(60):
        need = holds & ~(f_lo > 0)
        if not need.any():
            break
        u_lo[need] -= 5.0
        f_lo[need] = mu_of(u_lo[need], np.flatnonzero(need)) - mu[need]
    todo = holds & (mu_rest - mu < 0)

    def F(u, idx):
        return mu_of(u, idx) - mu[idx]

    def converged(idx, u, fu, a, b):
        return (np.abs(fu) <= 1e-3 * rtol * mu[idx]) | (np.abs(b - a) <= 1e-3 * rtol)

    lo, hi = np.where(todo, u_lo, 0.0), np.where(todo, u_hi, 1.0)
    flo, fhi = np.where(todo, f_lo, 1.0), np.where(todo, mu_rest - mu, -1.0)
    u = u_hi.copy()
    if todo.any():
        t = np.flatnonzero(todo)
        u[t] = illinois(
            lambda x, i: F(x, t[i]),
            lo[t],
            hi[t],
            flo[t],
            fhi[t],
            lambda i, x, f, a, b: converged(t[i], x, f, a, b),
            80,
        )
    q = np.where(holds, L - np.exp(u), np.nan)
    T = np.full_like(rc, np.nan)
    r_h = np.full_like(rc, np.nan)
    if holds.any():
        h = np.flatnonzero(holds)
        tau, _ = sh.region2_batch(mat, q[h], L[h], rtol)
        r_h[h] = rc[h] * np.exp(tau)
        with np.errstate(invalid="ignore", divide="ignore"):
            a_m, b_m = sh.region3_batch(mat, q[h], np.log(r_m / r_h[h]), rtol)
            T[h] = np.where(r_h[h] < r_m, mat.T_radial(a_m, b_m), np.nan)
    return dict(r_c=rc, mu_s=mu, T_release=T, mu_rest=mu_rest, holds=holds, r_h=r_h, R_h=q * r_h)


def rim_radius_batch(mat, rh, Rh, r_m, rtol):
    """Deformed radius ``R(r_m)`` of the held edge for holes ``(r_h, R_h)`` (region 3)."""
    _, b = sh.region3_batch(mat, Rh / rh, np.log(r_m / rh), rtol)
    return b * r_m


def fold_family(mat, r_c, r_m, n, rtol):
    """States at fixed ``r_c`` from rest (``q = 1``) to the fold's end (``q -> 1/r_c``).

    Parametrised by ``q`` (geometrically crowded towards ``1/r_c``, where
    ``T_ext -> T_max``): one batch integration of each region, no root finding.
    Returns ``dict(r_h, R_h, mu_c, T_ext, valid)`` ordered by ``r_h``.
    """
    L = 1.0 / r_c
    u = np.geomspace(1e-6, 1.0, n)
    q = L - (L - 1.0) * u
    q[-1] = 1.0
    Ls = np.full(n, L)
    tau, N = sh.region2_batch(mat, q, Ls, rtol)
    r_h = r_c * np.exp(tau)
    with np.errstate(invalid="ignore", divide="ignore"):
        a_m, b_m = sh.region3_batch(mat, q, np.log(r_m / r_h), rtol)
        T = mat.T_radial(a_m, b_m)
    T[-1] = 0.0
    mu = capstan_mu_c(np.full(n, mat.W1(L, L)), N)
    valid = np.isfinite(mu) & (N > 0) & (r_h < r_m) & np.isfinite(T)
    order = np.argsort(r_h)
    return {
        "r_h": r_h[order],
        "R_h": (q * r_h)[order],
        "mu_c": mu[order],
        "T_ext": T[order],
        "valid": valid[order],
    }
