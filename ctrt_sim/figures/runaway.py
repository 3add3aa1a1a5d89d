"""Where is the release a runaway? The sign of ``d mu_c / d r_c`` at fixed ``T_ext``.

The paper (Sect. 2.1.2) argues a slip feeds itself: ``r_c`` grows and the pocket needs
more friction. That holds where ``mu_c`` rises with ``r_c`` at the frozen edge tension.
Where it falls (strain-stiffening sheets at strong stretch) the slip re-sticks, or with
``mu_k = mu_s`` creeps, unless ``mu_k`` is already below the least ``mu_c`` ahead (up to
where the fold vanishes; the simulator's rule): then it runs away at once. The boundary
``r_b(T)`` (``d mu_c/d r_c = 0``) is a root at tension levels, a grid only brackets it;
the Hookean folds that are not realizable (``R' >= 0``, Sect. 2.1.3) are bounded by a
bisection on the model's validity flag. Lengths in coin radii, tensions in T0.
"""

from __future__ import annotations

import numpy as np

from .._checks import R_M_DEFAULT
from ..errors import CtrtError, SolverError
from ..model._roots import brent
from ..model.batch import equilibrium_batch
from ..model.catalog import get_material, label, shipped
from ..model.equilibrium import equilibrium
from ..output._mpl import caption, figure
from .data import RELEASE_MU, release_lines

TRICK_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
T_TOP = 0.4  # T_ext axis (T0)
T_TALL = 0.8  # T_ext axis of a panel with folds that are not realizable (they lie near T_max)
DT = 0.02  # spacing of the tension levels where the boundary is solved (T0)
H = 5e-4  # central-difference step of the slope d mu_c/d r_c (coin radii)
RTOL = 1e-8  # solver tolerance of those solves (their noise in the slope: ~2e-5)
MAP_RTOL = 1e-6  # of the grid that brackets the roots (its slope only brackets them)
NARROW = 0.1  # half-width of the first bracket round a root (fraction of a grid cell)
XTOL = 1e-6  # resolution of a root in r_c (coin radii)
NEAR = 1e-3  # "near T_max": T_ext = (1 - NEAR) T_max
PROBE_RTOL = 1e-5  # tolerance of the states that only probe the validity flag
PROBES = 8  # points closing in on the fold's end, where a falling interval meets it
BISECT = 24  # bisection steps of a validity boundary (resolution: bracket / 2^24, 6e-8)
RED, BLUE, LINE = "#fc9272", "#9ecae1", "#08306b"
TMAX_LABEL = r"$T_{max}(r_c)$: no fold above it (grey)"
UNREAL_LABEL = "Hookean fold not realizable ($R' \\geq 0$)"


def mu_slope(mat, r_c: float, T: float, r_m: float = R_M_DEFAULT) -> float:
    """``d mu_c/d r_c`` at fixed ``T_ext`` by a central difference of two scalar solves.

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, T, r_m : float
        The state: material radius, edge tension (T0), held edge.

    Returns
    -------
    float
        The slope, per coin radius.
    """

    def mu(r):
        return equilibrium(r, T, material=mat, r_m=r_m, rtol=RTOL).mu_c

    return (mu(r_c + H) - mu(r_c - H)) / (2 * H)


def boundary_root(mat, T: float, lo: float, hi: float, r_m: float = R_M_DEFAULT) -> float:
    """``r_c`` in ``[lo, hi]`` where ``d mu_c/d r_c = 0`` at ``T_ext = T`` (Brent).

    Parameters
    ----------
    mat : Material
        The sheet.
    T, lo, hi, r_m : float
        The edge tension (T0), a bracket in ``r_c`` where the slope changes sign, the
        held edge.

    Returns
    -------
    float
        The boundary ``r_b(T)`` (coin radii), to :data:`XTOL`.

    Raises
    ------
    SolverError
        The slope does not change sign over the bracket.
    """
    return brent(
        lambda r: mu_slope(mat, r, T, r_m), lo, hi, xtol=XTOL, what=f"r_b at T_ext = {T:g}"
    )


def slope_map(model, params, r_c, T, r_m=R_M_DEFAULT, tmax=None):
    """``mu_c`` and ``d mu_c/d r_c`` at fixed ``T_ext`` on a grid of ``r_c`` by tension levels.

    All states with ``T_ext < T_max(r_c)`` in one batch at :data:`MAP_RTOL`; the slope is
    the grid's (``numpy.gradient`` along ``r_c``): it brackets the roots (at :data:`RTOL`).

    Parameters
    ----------
    model, params : str, dict
        A catalogue name and its parameters.
    r_c, T : ndarray
        Material radii (columns, coin radii) and tension levels (rows, T0).
    r_m : float
        The held edge.
    tmax : ndarray, optional
        ``T_max`` on ``r_c``, when known.

    Returns
    -------
    dict
        ``T, mu_c, slope, valid, T_max``: ``T`` the grid's tensions, ``mu_c`` and
        ``slope`` ``nan`` where no realizable fold exists, ``valid`` False there,
        ``T_max`` per column (``nan`` beyond the material's limit).
    """
    mat = get_material(model, **params)
    tmax = _t_max(mat, r_c, r_m) if tmax is None else tmax
    mu, valid, _ = _map_states(mat, r_c, T, tmax, r_m)
    return _with_slope(mu, valid, r_c, T, tmax)


def _map_states(mat, r_c, T, tmax, r_m, probe=None):
    """``mu_c`` and the validity flag on the grid ``r_c`` by ``T`` (see :func:`slope_map`),
    and the flag of the states ``probe = (r_c, T_ext)`` (arrays, or None) solved in the
    same batch: a batch costs about the same for a few more states."""
    R, TT = np.meshgrid(r_c, T)
    live = TT < tmax[None, :]  # False where T_max is nan
    mu = np.full(R.shape, np.nan)
    valid = np.zeros(R.shape, bool)
    pr, pt = (np.empty(0), np.empty(0)) if probe is None else probe
    if live.any() or pr.size:
        rc, t = np.r_[R[live], pr], np.r_[TT[live], pt]
        d = equilibrium_batch(rc, t, material=mat, r_m=r_m, rtol=MAP_RTOL)
        n = int(live.sum())
        mu[live] = np.where(d["valid"][:n], d["mu_c"][:n], np.nan)
        valid[live] = d["valid"][:n]
        return mu, valid, d["valid"][n:]
    return mu, valid, np.zeros(0, bool)


def _with_slope(mu, valid, r_c, T, tmax):
    """The dict of :func:`slope_map` from the grid's ``mu_c`` and validity flag."""
    with np.errstate(invalid="ignore"):
        slope = np.gradient(mu, r_c, axis=1)
    return dict(T=np.meshgrid(r_c, T)[1], mu_c=mu, slope=slope, valid=valid, T_max=tmax)


def _t_max(mat, r_c, r_m):
    """``T_max`` per ``r_c`` (``nan`` beyond the material's limit)."""
    tmax = np.full(len(r_c), np.nan)
    ok = mat.top_within_limit(r_c)
    if ok.any():
        tmax[ok] = equilibrium_batch(r_c[ok], 0.0, material=mat, r_m=r_m)["T_max"]
    return tmax


def _valid(mat, r_c, T, r_m, rtol=1e-8):
    """The model's validity flag of the states ``(r_c, T)`` (arrays)."""
    return equilibrium_batch(r_c, T, material=mat, r_m=r_m, rtol=rtol)["valid"]


def _root(mat, T, r_c, slope, a, r_m):
    """The boundary in the grid cell ``[r_c[a], r_c[a + 1]]``: first in a narrow bracket
    round the grid slope's linear root (few solves), else in the cell, else in the cell
    widened by a point each side (a root near a grid point). Bracket ends stay ``H``
    inside the grid (Gent: beyond locking)."""
    n, b = len(r_c), a + 1
    guess = r_c[a] - slope[a] * (r_c[b] - r_c[a]) / (slope[b] - slope[a])
    w = NARROW * (r_c[b] - r_c[a])
    for lo, hi in (
        (guess - w, guess + w),
        (r_c[a], r_c[b]),
        (r_c[max(a - 1, 0)], r_c[min(b + 1, n - 1)]),
    ):
        lo, hi = max(lo, r_c[0] + H), min(hi, r_c[-1] - H)
        try:
            return boundary_root(mat, T, lo, hi, r_m)
        except SolverError:
            last = (lo, hi)
    raise SolverError(f"r_b at T_ext = {T:g}: no sign change on [{last[0]:.6g}, {last[1]:.6g}]")


def _falling(mat, T, r_c, slope, tmax, r_m):
    """The interval of ``r_c`` where ``mu_c`` falls at tension ``T``: ``(lo, hi, hi_is_root)``
    or None. An end is a root of the slope, or the fold's edge: its first grid point on
    the left, and past its end on the right (the drawing clips at ``T_max``)."""
    fin = np.flatnonzero(np.isfinite(slope))
    neg = fin[slope[fin] < 0]
    if not neg.size:
        return None
    i, j = neg[0], neg[-1]
    if np.any(slope[i : j + 1] >= 0) or not np.all(np.isfinite(slope[i : j + 1])):
        raise SolverError(
            f"runaway figure: mu_c falls on more than one interval of r_c at T_ext = {T:g}"
        )
    lo = r_c[i] if i == fin[0] else _root(mat, T, r_c, slope, i - 1, r_m)
    if j < fin[-1]:
        return lo, _root(mat, T, r_c, slope, j, r_m), True
    return (lo, *_toward_fold_end(mat, T, r_c, tmax, j, r_m))


def _toward_fold_end(mat, T, r_c, tmax, j, r_m):
    """The right end of a falling interval that reaches the grid's last slope, ``r_c[j]``:
    a root between it and the fold's end (probed at points closing in on the end, where
    the slope of a decreasing ``T_max`` turns steeply positive), or past the end
    (``(r, False)``; the drawing clips at ``T_max``)."""
    m = np.flatnonzero(T < tmax)[-1]  # the last column in the fold
    past = r_c[min(m + 1, len(r_c) - 1)]
    if m + 1 >= len(r_c) or not np.isfinite(tmax[m + 1]):
        return past, False
    r_e = r_c[m] + (tmax[m] - T) / (tmax[m] - tmax[m + 1]) * (r_c[m + 1] - r_c[m])
    a = max(r_c[j], r_c[0] + H)  # the slope's solves stay on the grid (Gent: locking)
    for k in range(1, PROBES + 1):
        r = r_c[j] + (r_e - r_c[j]) * (1 - 0.5**k)
        try:
            if mu_slope(mat, r, T, r_m) > 0:
                return boundary_root(mat, T, a, r, r_m), True
        except CtrtError:  # past the fold's end
            break
        a = r
    return past, False


def falling_region(mat, r_c, levels, slope, tmax, r_m=R_M_DEFAULT):
    """Where ``mu_c`` falls with ``r_c`` at fixed ``T_ext``, level by level, its ends roots
    of the slope (or the fold's edges). One level past the last, the boundary is continued
    through its last two roots (the drawing clips it at ``T_max``).

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, levels, slope, tmax : ndarray
        The grid (coin radii), its tension levels (T0), its slope (levels by ``r_c``,
        ``nan`` outside the realizable folds) and ``T_max`` on it.
    r_m : float
        The held edge.

    Returns
    -------
    dict
        ``T, lo, hi, boundary`` per level (``nan`` where ``mu_c`` nowhere falls;
        ``boundary`` is ``hi`` where that is a root) and ``extrapolated`` (the index of
        the continued level, or None).
    """
    n = len(levels)
    lo, hi, b = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for k, T in enumerate(levels):
        f = _falling(mat, float(T), r_c, slope[k], tmax, r_m)
        if f is not None:
            lo[k], hi[k] = f[:2]
            b[k] = hi[k] if f[2] else np.nan
    ext = None
    roots = np.flatnonzero(np.isfinite(b))
    if roots.size >= 2 and roots[-1] + 1 < n and np.isnan(lo[roots[-1] + 1]):
        k = roots[-1]
        if roots[-2] == k - 1:
            ext = k + 1
            lo[ext] = lo[k]
            hi[ext] = b[ext] = max(lo[k], 2 * b[k] - b[k - 1])
    return dict(T=np.asarray(levels, float), lo=lo, hi=hi, boundary=b, extrapolated=ext)


def _bisect(good, lo, hi, steps=BISECT):
    """Vectorised bisection: ``good(lo)`` True, ``good(hi)`` False; returns ``hi``."""
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        g = good(mid)
        lo, hi = np.where(g, mid, lo), np.where(g, hi, mid)
    return hi


def unrealizable(mat, r_c, tmax, r_m=R_M_DEFAULT, near_valid=None):
    """The folds that exist in the model but are not realizable (the validity flag
    False: Hookean, ``R' >= 0`` in the fold), as a region under ``T_max``.

    Found where the state at ``(1 - NEAR) T_max`` is not valid; per column the lowest
    such tension is a bisection on the flag, and the region's end along ``r_c`` (where
    it meets ``T_max``) a bisection between the last such column and the next.

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, tmax : ndarray
        The grid (coin radii) and ``T_max`` on it (T0, ``nan`` beyond the limit).
    r_m : float
        The held edge.
    near_valid : ndarray of bool, optional
        The flag of the states at ``(1 - NEAR) T_max`` of the columns where ``T_max`` is
        finite, when already solved (:func:`_panel_data` solves them with its map).

    Returns
    -------
    dict or None
        ``r, T_lo, T_hi`` per column, ``r_end, T_end`` (the closing point), or None
        where every fold is realizable.
    """
    fin = np.flatnonzero(np.isfinite(tmax))
    bad = np.zeros(len(r_c), bool)  # a loose tolerance: only the flag is wanted
    if near_valid is None:
        near_valid = _valid(mat, r_c[fin], tmax[fin] * (1 - NEAR), r_m, rtol=PROBE_RTOL)
    bad[fin] = ~near_valid
    if not bad.any():
        return None
    cols = np.flatnonzero(bad)
    if np.any(np.diff(cols) != 1) or cols[-1] + 1 >= len(r_c):
        raise SolverError("runaway figure: the folds that are not realizable are not one region")
    rc, top = r_c[cols], tmax[cols] * (1 - NEAR)
    lo = np.where(_valid(mat, rc, 0.0, r_m), 0.0, top)
    t_lo = _bisect(lambda T: _valid(mat, rc, T, r_m), lo, np.maximum(top, lo))

    def near_ok(r):
        return _valid(mat, r, _t_max(mat, r, r_m) * (1 - NEAR), r_m)

    r_end = float(_bisect(near_ok, np.array([r_c[cols[-1] + 1]]), np.array([rc[-1]]))[0])
    t_end = float(_t_max(mat, np.array([r_end]), r_m)[0])
    return dict(r=rc, T_lo=t_lo, T_hi=tmax[cols], r_end=r_end, T_end=t_end)


def _panel_data(mat, grid, r_m):
    """The data of one material's panel (see :func:`runaway_data`)."""
    lock = mat.lock_r_c()
    r_c = grid if lock is None else np.union1d(grid[grid > lock], [lock * (1 + 1e-6)])
    tmax = _t_max(mat, r_c, r_m)
    # the map to T_TOP and the states near T_max that find the folds that are not
    # realizable, in one batch; with such folds the map goes on to T_TALL
    fin = np.isfinite(tmax)
    levels = np.linspace(0.0, T_TOP, round(T_TOP / DT) + 1)
    mu, valid, near = _map_states(mat, r_c, levels, tmax, r_m, (r_c[fin], tmax[fin] * (1 - NEAR)))
    unreal = unrealizable(mat, r_c, tmax, r_m, near_valid=near)
    top = T_TOP if unreal is None else T_TALL  # a taller axis shows them (near T_max)
    if unreal is not None:
        more = np.linspace(0.0, T_TALL, round(T_TALL / DT) + 1)[levels.size :]
        mu2, valid2, _ = _map_states(mat, r_c, more, tmax, r_m)
        levels, mu, valid = np.r_[levels, more], np.r_[mu, mu2], np.r_[valid, valid2]
    d = _with_slope(mu, valid, r_c, levels, tmax)
    rel = release_lines(mat, RELEASE_MU, r_m)  # as the materials' release figure
    ok = np.isfinite(tmax)
    fall = falling_region(mat, r_c, levels, d["slope"], tmax, r_m)
    line_r, line_t = r_c[ok], tmax[ok]
    if unreal is not None:  # the region's closing point is on the T_max line too
        line_r, line_t = np.append(line_r, unreal["r_end"]), np.append(line_t, unreal["T_end"])
        order = np.argsort(line_r)
        line_r, line_t = line_r[order], line_t[order]
    at_rest = fall["boundary"][0]
    return dict(
        model=mat.name,
        params=mat.params(),
        r_c=r_c,
        lock=lock,
        top=top,
        release={mu: (c["r_c"], c["T_release"]) for mu, c in zip(RELEASE_MU, rel, strict=True)},
        falling=fall,
        unrealizable=unreal,
        T_max_line=(line_r, line_t),
        boundary_at_rest=None if np.isnan(at_rest) else float(at_rest),
        **d,
    )


def runaway_data(n_r: int = 72, r_m: float = R_M_DEFAULT) -> dict:
    """The data of the runaway figure, one panel per shipped material.

    Returns ``dict(r_c, panels, r_m)``; each panel has its ``r_c`` grid (from the locking
    limit ``lock``, None: none), ``top`` (its ``T_ext`` axis), ``T_max_line``, the
    :func:`slope_map` on levels :data:`DT` apart, ``falling`` (:func:`falling_region`),
    ``unrealizable`` (:func:`unrealizable`), ``release`` (each friction of
    :data:`RELEASE_MU` to its release locus ``(r_c, T_release)``, where the pocket holds at
    rest: :func:`~ctrt_sim.figures.data.release_lines`, as the materials' release figure)
    and ``boundary_at_rest`` (the root ``r_b(0)``, None where ``mu_c`` never falls at
    rest). Lengths in coin radii, tensions in T0.

    Parameters
    ----------
    n_r : int
        Grid size along ``r_c`` (it brackets the boundary's roots).
    r_m : float
        The held edge.
    """
    grid = np.linspace(0.05, 0.95, n_r)
    panels = [_panel_data(mat, grid, r_m) for mat in shipped()]
    return dict(r_c=grid, panels=panels, r_m=r_m)


def _regions(ax, p):
    """Red under ``T_max`` (the fold), blue where ``mu_c`` falls (clipped to the fold),
    the boundary from the same roots, and the hatched folds that are not realizable."""
    from matplotlib.patches import Polygon

    r, t = p["T_max_line"]
    fold = Polygon(
        np.column_stack([np.r_[r[0], r, r[-1]], np.r_[0.0, t, 0.0]]),
        closed=True,
        facecolor=RED,
        edgecolor="none",
        gid="fold",
    )
    ax.add_patch(fold)
    f = p["falling"]
    has = np.isfinite(f["lo"])
    if has.any():
        fill = ax.fill_betweenx(f["T"], f["lo"], f["hi"], where=has, color=BLUE, lw=0)
        fill.set_gid("falling")
        fill.set_clip_path(fold)
        rb, fin = np.asarray(f["boundary"], float), np.isfinite(f["boundary"])
        (ln,) = ax.plot(rb[fin], f["T"][fin], color=LINE, lw=1.2, gid="boundary")
        ln.set_clip_path(fold)
    u = p["unrealizable"]
    if u is not None:
        xy = np.r_[
            np.column_stack([u["r"], u["T_lo"]]),
            [[u["r_end"], u["T_end"]]],
            np.column_stack([u["r"], u["T_hi"]])[::-1],
        ]
        ax.add_patch(
            Polygon(
                xy,
                closed=True,
                facecolor="white",
                hatch="xxx",
                edgecolor="0.3",
                lw=0.6,
                gid="unrealizable",
            )
        )


def _visible_unrealizable(p) -> bool:
    u = p["unrealizable"]
    return u is not None and float(np.min(u["T_lo"])) < p["top"]


def _panel(ax, d, p):
    ax.set_facecolor("0.85")  # no fold: above T_max
    _regions(ax, p)
    ax.plot(*p["T_max_line"], color="black", lw=1.2, label=TMAX_LABEL)
    for mu, ls in zip(RELEASE_MU, ("--", ":"), strict=True):
        ax.plot(
            *p["release"][mu],
            ls,
            color="black",
            lw=1.3,
            label=rf"release tension, $\mu_s$ = {mu:g}",
        )
    if p["lock"] is not None:
        ax.axvspan(d["r_c"][0], p["lock"], facecolor="0.45", hatch="\\\\", edgecolor="0.3")
    ax.axvspan(*TRICK_RANGE, facecolor="none", edgecolor="#d62728", lw=1.2, ls="-.")
    ax.set(xlim=(d["r_c"][0], d["r_c"][-1]), ylim=(0, p["top"]))
    title = label(get_material(p["model"], **p["params"]))
    if p["top"] != T_TOP:
        title += f" (note the $T_{{ext}}$ axis, to {p['top']:g})"
    ax.set_title(title, fontsize=10)
    b = p["boundary_at_rest"]
    if b is not None:
        ax.text(
            0.98,
            0.96,
            f"at rest $\\mu_c$ falls with $r_c$ below $r_c$ = {b:.3f}",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8.5,
            bbox=dict(facecolor="white", alpha=0.85, edgecolor="none"),
            gid="boundary_at_rest",
        )


def _legend_handles(d, used):
    from matplotlib.patches import Patch

    handles = [
        Patch(color=RED, label=r"$d\mu_c/dr_c > 0$: a slip feeds itself (ejection)"),
        Patch(
            color=BLUE,
            label="$d\\mu_c/dr_c < 0$: a slip re-sticks or creeps, unless $\\mu_k$\n"
            "is below the least $\\mu_c$ ahead: then it runs away at once",
        ),
    ]
    if any(_visible_unrealizable(p) for p in d["panels"]):
        handles.append(Patch(facecolor="white", hatch="xxx", edgecolor="0.3", label=UNREAL_LABEL))
    if any(p["lock"] is not None for p in d["panels"]):
        lock = "no such sheet (Gent: beyond locking)"
        handles.append(Patch(facecolor="0.45", hatch="\\\\", edgecolor="0.3", label=lock))
    handles.append(
        Patch(facecolor="none", edgecolor="#d62728", ls="-.", label="the trick's range of $r_c$")
    )
    return handles + [ln for ln in used[0].lines if not ln.get_label().startswith("_")]


def build_runaway(d):
    """One panel per material, two columns: red where a slip feeds itself
    (``d mu_c/d r_c > 0``: ejection), blue where ``mu_c`` falls (a slip re-sticks or
    creeps unless ``mu_k`` is below the least ``mu_c`` ahead), grey where no fold exists
    (``T_ext > T_max``), hatched white where a fold exists but is not realizable. A
    spare panel holds the legend."""
    n = len(d["panels"])
    rows = -(-n // 2)
    fig, axs = figure(rows, 2, size=(10.5, 4.1 * rows), sharex=True)
    used = axs.flat[:n]
    for ax, p in zip(used, d["panels"], strict=True):
        _panel(ax, d, p)
    for k, ax in enumerate(used):
        if k >= n - 2:  # the lowest panel of each column
            ax.set_xlabel(r"$r_c$ (material radius on the coin edge; stretch on top $1/r_c$)")
            ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_ylabel(r"edge tension $T_{ext}/T_0$")
    handles = _legend_handles(d, used)
    if n % 2:  # the spare panel holds the legend
        spare = axs.flat[n]
        spare.set_axis_off()
        spare.legend(handles=handles, loc="center", fontsize=8.5, frameon=False)
    else:
        used[1].legend(handles=handles, loc="upper right", fontsize=7.5, framealpha=0.9)
    fig.suptitle(
        "Where is the release a runaway? The sign of $d\\mu_c/dr_c$ at fixed edge tension",
        fontsize=11,
    )
    caption(
        fig,
        f"extra (paper Sect. 2.1.2, the subcritical claim): r_m = {d['r_m']:g}; a slip starts "
        "on a release line, at the frozen T_ext. Red: mu_c rises with r_c, the slip feeds "
        "itself (ejection). Blue: mu_c falls as r_c grows, so the slip re-sticks (or, with "
        "mu_k = mu_s, creeps) unless mu_k is already below the least mu_c ahead (up to where "
        "the fold vanishes): then it runs away at once (Mooney-Rivlin at r_c = 0.15, mu_s "
        "0.6, mu_k 0.45). Boundary: roots of d mu_c/d r_c = 0 every 0.02 T0",
    )
    return fig
