"""Many equilibria at once: arrays of ``(r_c, T_ext)`` solved together with numpy.

Same physics and formulation as :mod:`ctrt_sim.shooting` (phase-plane
shooting from the hole), vectorised: each region is integrated for the whole
batch on a unit parameter ``s`` (region 2: ``ln b = ln q + s ln(1/(r_c q))``; region 3:
``t = s ln(r_m/r_h)``), and the hole stretch ``q`` of every element is found
by a vectorised bracketed secant (Illinois) iteration. For figures, sweeps and
tables. Units: coin radii and T0 = 4 G h0.
"""

from __future__ import annotations

import math

import numpy as np

from . import integrate
from .equilibrium import RTOL_RANGE, T_max, _number
from .errors import InputError
from .materials import get_material


def _region2(mat, q, L, rtol):
    """``(tau_c, N_c)``: ``ln(r_h/r_c)`` and ``W_1`` under the coin edge, per element."""
    a0 = mat.l1_free_vec(q)
    lq = np.log(q)
    span = np.log(L) - lq  # integrate in ln b: b spans up to a factor 1/r_c

    def f(s, y):
        a, _, N = y
        b = np.exp(lq + s * span)
        W1, W2, W11, W12 = mat.derivs(a, b)
        g = span * b / (a + b)
        return (g * (W2 + W1 - W12 * (a + b)) / W11, g, g * (W2 + N))

    a, tau, N = integrate.solve_batch(
        f, (a0, np.zeros_like(q), np.zeros_like(q)), rtol, 1e-6 * rtol
    )
    bad = ~(a0 > 0) | ~(a > 0)
    return np.where(bad, np.nan, tau), np.where(bad, np.nan, N)


def _region3(mat, q, t_end, rtol):
    """``T_ext`` at the rim, per element."""
    a0 = mat.l1_free_vec(q)

    def f(s, y):
        a, b = y
        W1, W2, W11, W12 = mat.derivs(a, b)
        return (t_end * (W2 - W1 - W12 * (a - b)) / W11, t_end * (a - b))

    a, b = integrate.solve_batch(f, (a0, q.copy()), rtol, 1e-6 * rtol)
    W1 = mat.derivs(a, b)[0]
    return W1 / (4.0 * b)


def _inputs(material, r_m, rtol, r_c, x, name):
    """Check and flatten batch arguments: ``r_c`` in (0, 1), ``x`` finite and >= 0."""
    mat = get_material(material)
    r_m = _number("r_m", r_m, 1.0, None, lo_open=False)
    rtol = _number("rtol", rtol, RTOL_RANGE[0], RTOL_RANGE[1], False, False)
    rc, xs = np.broadcast_arrays(np.asarray(r_c, dtype=float), np.asarray(x, dtype=float))
    shape = rc.shape
    rc, xs = rc.ravel().copy(), xs.ravel().copy()
    if not np.all((rc > 0) & (rc < 1)):
        raise InputError("r_c: every value must be in (0, 1)")
    if not np.all(np.isfinite(xs) & (xs >= 0)):
        raise InputError(f"{name}: every value must be finite and >= 0")
    return mat, r_m, rtol, rc, xs, shape


def _illinois_q(mat, rc, T, L, tmax, r_m, rtol):
    """Vectorised Illinois iteration for ``T_ext(q) = T`` on ``[1, L]``; returns
    ``(q, tau_c, N_c)``.

    As in the scalar solver, the root is sought in coordinates that make the
    function nearly straight: ``y = T_ext/T_max ~ 1 - (1 - x)^p`` with
    ``x = (q - 1)/(L - 1)``, so ``F = ln(1 - y) - ln(1 - T/T_max)`` is close to
    linear in ``z = ln(1 - x)``. ``F(0) = -ln(1 - T/T_max) > 0`` is exact; the far
    end ``z = ln(1e-15)`` (a fold 1e-15 from vanishing) starts from the p = 2 model.
    """
    lyt = np.log1p(-T / tmax)
    z_lo = math.log(1e-15)
    lo, hi = np.full_like(rc, z_lo), np.zeros_like(rc)
    flo, fhi = 2.0 * z_lo - lyt, -lyt
    q = np.full_like(rc, np.nan)
    tau_c = np.full_like(rc, np.nan)
    N_c = np.full_like(rc, np.nan)
    side = np.zeros_like(rc)
    todo = np.ones(rc.shape, bool)
    for _ in range(60):
        if not todo.any():
            break
        idx = np.flatnonzero(todo)
        z = (lo[idx] * fhi[idx] - hi[idx] * flo[idx]) / (fhi[idx] - flo[idx])
        x = 1.0 - np.expm1(z) * (L[idx] - 1.0)
        tau, N = _region2(mat, x, L[idx], rtol)
        r_h = rc[idx] * np.exp(tau)
        Tx = _region3(mat, x, np.log(r_m / r_h), rtol)
        y = np.minimum(Tx / tmax[idx], 1.0 - 1e-16)
        fz = np.log1p(-y) - lyt[idx]
        q[idx], tau_c[idx], N_c[idx] = x, tau, N
        pos = fz > 0
        # Illinois: halve the stale end's value when the same side moves twice
        hi[idx] = np.where(pos, z, hi[idx])
        fhi[idx] = np.where(pos, fz, np.where(side[idx] == -1, 0.5 * fhi[idx], fhi[idx]))
        lo[idx] = np.where(~pos, z, lo[idx])
        flo[idx] = np.where(~pos, fz, np.where(side[idx] == 1, 0.5 * flo[idx], flo[idx]))
        side[idx] = np.where(pos, 1, -1)
        conv = np.abs(Tx - T[idx]) <= 1e-3 * rtol * np.maximum(T[idx], 1e-300)
        conv |= np.abs(hi[idx] - lo[idx]) <= 1e-3 * rtol * np.abs(z)
        conv |= ~np.isfinite(fz)
        todo[idx[conv]] = False
    return q, tau_c, N_c


def equilibrium_batch(r_c, T_ext, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """Solve many states at once; ``r_c`` and ``T_ext`` broadcast against each other.

    Returns a dict of arrays: ``r_c, T_ext, r_h, R_h, T_top, T_bottom, mu_c, T_max``
    and ``valid`` (False, with ``nan`` values, where ``T_ext >= T_max`` or no
    fold exists). Hookean states use the closed form element by element.
    """
    mat, r_m, rtol, rc, T, shape = _inputs(material, r_m, rtol, r_c, T_ext, "T_ext")
    if mat.name == "hookean":
        return _hookean_batch(rc, T, r_m, shape)
    L = 1.0 / rc
    W1_top = mat.derivs(L, L)[0]
    top_ok = np.isfinite(W1_top)  # the stretch on the coin is within the material's limit
    tmax = np.full_like(rc, np.nan)
    if top_ok.any():
        tmax[top_ok] = _region3(mat, L[top_ok], np.log(r_m / rc[top_ok]), rtol)
    ok = top_ok & (T < tmax)
    q = np.where(T == 0, 1.0, np.nan)
    tau_c = np.full_like(rc, np.nan)
    N_c = np.full_like(rc, np.nan)
    # near T_max mu_c ~ -ln(1/r_c - q)/pi amplifies errors in q by ~T_max/(T_max - T):
    # solve those elements with a tighter tolerance (buckets of powers of ten)
    with np.errstate(divide="ignore", invalid="ignore"):
        scale = np.clip(3.0 * (tmax - T) / tmax, 1e-4, 1.0)
    bucket = np.floor(np.log10(np.where(np.isfinite(scale), scale, 1.0)))
    run = ok & (T > 0)
    for b in np.unique(bucket[run]):
        sel = np.flatnonzero(run & (bucket == b))
        q[sel], tau_c[sel], N_c[sel] = _illinois_q(
            mat, rc[sel], T[sel], L[sel], tmax[sel], r_m, rtol * 10.0**b
        )
    rest = ok & (T == 0)
    if rest.any():
        tau, N = _region2(mat, np.ones(rest.sum()), L[rest], rtol)
        tau_c[rest], N_c[rest] = tau, N
    r_h = rc * np.exp(tau_c)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu = np.log(W1_top / N_c) / math.pi
    valid = ok & np.isfinite(mu) & (N_c > 0) & (r_h < r_m)
    nan = np.nan
    out = dict(
        r_c=rc,
        T_ext=T,
        r_h=np.where(valid, r_h, nan),
        R_h=np.where(valid, q * r_h, nan),
        T_top=W1_top * rc / 4.0,
        T_bottom=np.where(valid, N_c * rc / 4.0, nan),
        mu_c=np.where(valid, mu, nan),
        T_max=tmax,
        valid=valid,
    )
    return {k: v.reshape(shape) for k, v in out.items()}


def _hookean_batch(rc, T, r_m, shape):
    from .equilibrium import equilibrium
    from .errors import NoEquilibriumError

    keys = ("r_h", "R_h", "T_top", "T_bottom", "mu_c")
    out = {k: np.full(rc.shape, np.nan) for k in keys}
    out["valid"] = np.zeros(rc.shape, bool)
    out["T_max"] = np.array([T_max(x, material="hookean", r_m=r_m) for x in rc])
    for i, (x, t) in enumerate(zip(rc, T, strict=True)):
        try:
            e = equilibrium(x, t, material="hookean", r_m=r_m)
        except NoEquilibriumError:
            continue
        for k in keys:
            out[k][i] = getattr(e, k) if e.valid else np.nan
        out["valid"][i] = e.valid
    out["r_c"], out["T_ext"] = rc, T
    return {k: v.reshape(shape) for k, v in out.items()}


def release_tension_batch(
    r_c, mu_s, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
):
    """Release tensions for many ``(r_c, mu_s)`` at once (broadcast); see
    :func:`ctrt_sim.release_tension`.

    ``mu_c`` depends on region 2 alone (DESIGN.md 2), so the root ``mu_c(q) =
    mu_s`` is found with region-2 integrations only, in ``u = ln(1/r_c - q)``
    where ``mu_c`` is close to linear; one region-3 integration then gives
    ``T_ext``. Returns a dict of arrays ``r_c, mu_s, T_release, mu_rest, holds``
    (``holds`` False where the pocket cannot hold at rest: ``T_release = nan``),
    plus ``r_h``, ``R_h`` at release.
    """
    mat, r_m, rtol, rc, mu, shape = _inputs(material, r_m, rtol, r_c, mu_s, "mu_s")
    if mat.name == "hookean":
        from .equilibrium import release_state
        from .errors import NoEquilibriumError

        out = {k: np.full(rc.shape, np.nan) for k in ("T_release", "mu_rest", "r_h", "R_h")}
        for i, (x, m) in enumerate(zip(rc, mu, strict=True)):
            out["mu_rest"][i] = _hk_mu_rest(x)
            try:
                s = release_state(x, m, material="hookean", r_m=r_m)
            except NoEquilibriumError:
                continue
            out["T_release"][i], out["r_h"][i], out["R_h"][i] = s.T_ext, s.r_h, s.R_h
        # holds: the pocket holds at rest; T_release is nan where, although it holds,
        # the Hookean release state is not realizable (r_c < 1/3 near T_max)
        out.update(r_c=rc, mu_s=mu, holds=out["mu_rest"] <= mu)
        return {k: v.reshape(shape) for k, v in out.items()}
    L = 1.0 / rc
    W1_top = mat.derivs(L, L)[0]

    def mu_of(u, idx):
        q = L[idx] - np.exp(u)
        _, N = _region2(mat, q, L[idx], rtol)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(N > 0, np.log(W1_top[idx] / N) / math.pi, np.inf)

    u_hi = np.log(L - 1.0)
    mu_rest = np.full_like(rc, np.nan)
    top_ok = np.flatnonzero(np.isfinite(W1_top))  # beyond a material's limit: no pocket
    if top_ok.size:
        mu_rest[top_ok] = mu_of(u_hi[top_ok], top_ok)
    holds = mu_rest <= mu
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
    lo, hi = u_lo.copy(), u_hi.copy()  # f(lo) > 0 >= f(hi)
    flo, fhi = f_lo, mu_rest - mu
    u = u_hi.copy()
    todo = holds & (fhi < 0)
    side = np.zeros_like(rc)
    for _ in range(80):
        if not todo.any():
            break
        idx = np.flatnonzero(todo)
        x = (lo[idx] * fhi[idx] - hi[idx] * flo[idx]) / (fhi[idx] - flo[idx])
        fx = mu_of(x, idx) - mu[idx]
        u[idx] = x
        pos = fx > 0
        lo[idx] = np.where(pos, x, lo[idx])
        flo[idx] = np.where(pos, fx, np.where(side[idx] == 1, 0.5 * flo[idx], flo[idx]))
        hi[idx] = np.where(~pos, x, hi[idx])
        fhi[idx] = np.where(~pos, fx, np.where(side[idx] == -1, 0.5 * fhi[idx], fhi[idx]))
        side[idx] = np.where(pos, -1, 1)
        conv = (np.abs(fx) <= 1e-3 * rtol * mu[idx]) | (np.abs(hi[idx] - lo[idx]) <= 1e-3 * rtol)
        todo[idx[conv | ~np.isfinite(fx)]] = False
    q = np.where(holds, L - np.exp(u), np.nan)
    T = np.full_like(rc, np.nan)
    r_h = np.full_like(rc, np.nan)
    if holds.any():
        h = np.flatnonzero(holds)
        tau, _ = _region2(mat, q[h], L[h], rtol)
        r_h[h] = rc[h] * np.exp(tau)
        T[h] = _region3(mat, q[h], np.log(r_m / r_h[h]), rtol)
    out = dict(r_c=rc, mu_s=mu, T_release=T, mu_rest=mu_rest, holds=holds, r_h=r_h, R_h=q * r_h)
    return {k: v.reshape(shape) for k, v in out.items()}


def _hk_mu_rest(r_c):
    from . import hookean as hk

    return hk.mu_c(r_c, hk.rest_hole(r_c))
