"""The paper's figure set (Meng et al., Figs. 6-9 and 12-17) and extras, as PNG.

Each figure has a pure data function (``figNN_data()``: plain floats and numpy
arrays, no matplotlib) and a drawing function (``build_figNN(data)`` returning a
matplotlib ``Figure``), so tests can check what is plotted against the model;
:data:`FIGURES` pairs them by file name. ``main(args)`` (``ctrt-sim figures
[--out DIR]``) writes the whole set with :func:`make_figures`. Conventions follow the paper:
lengths in coin radii R_c, tensions in T0 = 4 G h0, sheet rim at r_m = 1.2.

Plot conventions: a *dashed* line is a state that is not physically realizable
(a Hookean fold with R' >= 0 inside region 2, paper Sect. 2.1.3), except in
Fig. 8 (tangential tension), Fig. 17 (the stability limit, as in the paper) and
the timeline (reference lines), where the legend says so. States the model does
not have (beyond T_max, beyond a material's stretch limit) are not drawn.
matplotlib is imported lazily, inside the drawing functions, with the Agg canvas.
"""

from __future__ import annotations

import math
import os
import sys
import time
from pathlib import Path

import numpy as np

from . import hookean as hk
from .equilibrium import T_max, equilibrium, equilibrium_at_hole
from .errors import CtrtError, NoEquilibriumError
from .materials import get_material

R_M = 1.2  # paper: "we have chosen r_m = 1.2 somewhat arbitrarily"
PROFILE_RC = (0.5, 0.2)  # Figs. 7-9, 13, 14: panels (a) and (b)
TENSIONS = (0.0, 0.05, 0.10, 0.15, 0.20)  # "various" T_ext in T0, below T_max(0.5)
MODEL_TENSIONS = (0.0, 0.10)  # Figs. 13, 14: (a) and (b)
FIG12_RC = (0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7)
FIG16_RC = (0.2, 0.3, 0.5, 0.7)
FIG17_MU = (0.6, 0.8, 1.1)  # 1.1: latex on aluminium (paper ref. 16)
MU_YMAX = 2.0
SCENE = "classic_quarter.toml"

MODEL_LABEL = {
    "hookean": "Hookean",
    "neo-hookean": "neo-Hookean",
    "mooney-rivlin": r"Mooney-Rivlin ($C_{01}/C_{10}=0.1$)",
    "gent": r"Gent ($J_m=30$)",
}
# line widths so that near-coincident curves stay visible (thick under thin)
MODEL_LW = {"hookean": 1.6, "neo-hookean": 3.2, "mooney-rivlin": 2.0, "gent": 1.1}
MODEL_COLOR = {
    "hookean": "black",
    "neo-hookean": "tab:blue",
    "mooney-rivlin": "tab:orange",
    "gent": "tab:green",
}


def materials4():
    """The four materials compared in the extras: ``[(key, material), ...]``."""
    return [
        ("hookean", get_material("hookean")),
        ("neo-hookean", get_material("neo-hookean")),
        ("mooney-rivlin", get_material("mooney-rivlin", C01_over_C10=0.1)),
        ("gent", get_material("gent", J_m=30)),
    ]


# ============================================================================ data


def _tmax_or_nan(r_c, material, r_m):
    try:
        return T_max(float(r_c), material=material, r_m=r_m)
    except CtrtError:
        return math.nan


def within_limit(material, r_c):
    """Mask of ``r_c`` whose stretch on top of the coin (``1/r_c``) the material can take
    (Gent locks; the others are unlimited)."""
    L = 1.0 / np.asarray(r_c, dtype=float)
    with np.errstate(all="ignore"):
        W1 = np.asarray(get_material(material).derivs(L, L)[0], dtype=float)
    return np.isfinite(W1) & (W1 > 0)


def fold_end(T_ext, material, r_m=R_M, lo=0.01, hi=0.999):
    """The ``r_c`` where ``T_max(r_c) = T_ext``: there ``r_h -> r_c`` and ``R_h -> 1``
    (the fold vanishes). ``1.0`` for ``T_ext = 0``; ``nan`` if ``T_ext`` exceeds
    ``T_max`` everywhere in ``[lo, hi]``. ``T_max`` falls with ``r_c``."""
    from scipy.optimize import brentq

    if T_ext <= 0.0:
        return 1.0
    grid = np.linspace(lo, hi, 40)
    tm = np.array([_tmax_or_nan(x, material, r_m) for x in grid])
    above = np.flatnonzero(np.isfinite(tm) & (tm > T_ext))
    if above.size == 0:
        return math.nan
    i = above[-1]
    if i == grid.size - 1:
        return math.nan  # still holds at hi: the end is beyond the grid
    return brentq(
        lambda x: _tmax_or_nan(x, material, r_m) - T_ext, grid[i], grid[i + 1], xtol=1e-12
    )


def rh_vs_rc(material, T_ext, *, r_m=R_M, n=120, lo=0.01):
    """Hole radius ``R_h`` against ``r_c`` at fixed edge tension (batch solver).

    Returns ``dict(T_ext, r_c, R_h, r_c_end)``: only valid states, on a grid
    crowded towards ``r_c_end`` (where ``R_h -> 1``, see :func:`fold_end`).
    ``r_c_end`` is ``nan`` when the computed curve does not reach it (the states
    near the end are not realizable, or the end lies beyond the grid).
    """
    from .batch import equilibrium_batch

    end = fold_end(T_ext, material, r_m, lo=lo)
    hi = end if math.isfinite(end) else 0.999
    s = np.linspace(0.0, 1.0, n + 1)[:-1]
    r_c = lo + (hi - lo) * (1.0 - (1.0 - s) ** 2)
    if math.isfinite(end):  # a few points right at the end, where R_h bends up to 1
        r_c = np.concatenate([r_c, end - (end - r_c[-1]) * np.geomspace(0.3, 1e-4, 4)])
    d = equilibrium_batch(r_c, T_ext, material=material, r_m=r_m)
    ok = d["valid"] & np.isfinite(d["R_h"])
    if not (ok[-1] and math.isfinite(end)):
        end = math.nan
    return dict(T_ext=float(T_ext), r_c=r_c[ok], R_h=d["R_h"][ok], r_c_end=end)


def _mu_rest(material, r_c, r_m):
    try:
        return equilibrium(float(r_c), 0.0, material=material, r_m=r_m).mu_c
    except CtrtError:
        return math.nan


def release_locus(material, mu, *, r_m=R_M, n=120, lo=0.01, hi=0.99):
    """Stability limit (paper Fig. 17, dashed): the state with ``mu_c = mu`` for each ``r_c``.

    Returns ``dict(mu, r_c, R_h, T_release, ends)`` where the pocket holds at rest
    (``mu_c(r_c, T_ext = 0) <= mu``); elsewhere there is no release state. Where
    the locus stops because the rest state itself reaches ``mu_c = mu``, that
    ``r_c`` is found (``ends``) and the locus is closed there at ``T_release = 0``,
    on the ``T_ext = 0`` curve.
    """
    from scipy.optimize import brentq

    from .batch import release_tension_batch

    r_c = np.linspace(lo, hi, n)
    r_c = r_c[within_limit(material, r_c)]  # beyond a stretch limit the batch cannot integrate
    d = release_tension_batch(r_c, mu, material=material, r_m=r_m)
    ok = d["holds"] & np.isfinite(d["R_h"]) & np.isfinite(d["T_release"])
    f = d["mu_rest"] - mu
    ends, extra = [], []
    for i in np.flatnonzero(ok[:-1] != ok[1:]):
        if not (np.isfinite(f[i]) and np.isfinite(f[i + 1]) and f[i] * f[i + 1] < 0):
            continue  # the locus stops for another reason (e.g. not realizable)
        x = brentq(lambda x: _mu_rest(material, x, r_m) - mu, r_c[i], r_c[i + 1], xtol=1e-10)
        ends.append(x)
        inside = r_c[i] if ok[i] else r_c[i + 1]
        extra.append(x + (inside - x) * np.geomspace(0.5, 1e-3, 6))
    x_all, R_all, T_all = r_c[ok], d["R_h"][ok], d["T_release"][ok]
    if extra:
        xe = np.concatenate(extra)
        de = release_tension_batch(xe, mu, material=material, r_m=r_m)
        ke = de["holds"] & np.isfinite(de["R_h"]) & np.isfinite(de["T_release"])
        x0 = np.array(ends)
        R0 = np.array([equilibrium(x, 0.0, material=material, r_m=r_m).R_h for x in x0])
        x_all = np.concatenate([x_all, xe[ke], x0])
        R_all = np.concatenate([R_all, de["R_h"][ke], R0])
        T_all = np.concatenate([T_all, de["T_release"][ke], np.zeros(x0.size)])
    order = np.argsort(x_all)
    return dict(mu=float(mu), r_c=x_all[order], R_h=R_all[order], T_release=T_all[order], ends=ends)


def crossings(locus, T_ext):
    """Where the stability limit ``locus`` meets the curve at ``T_ext``: the ``r_c``
    with ``T_release(r_c) = T_ext`` (linear interpolation); ``(r_c, R_h)`` or None."""
    x, T, R = locus["r_c"], locus["T_release"], locus["R_h"]
    f = T - T_ext
    idx = np.flatnonzero((f[:-1] > 0) & (f[1:] <= 0))
    if idx.size == 0:
        return None
    i = idx[0]
    w = f[i] / (f[i] - f[i + 1])
    return float(x[i] + w * (x[i + 1] - x[i])), float(R[i] + w * (R[i + 1] - R[i]))


def profile_state(material, r_c, T_ext, *, r_m=R_M, n=160):
    """One equilibrium and its profile over the three regions, as plain arrays.

    Returns ``dict(material, r_c, T_ext, r_h, R_h, mu_c, valid, reason, r, R, T_r,
    T_phi, thickness, region)``, or ``dict(..., valid=False, reason=...)`` without
    arrays when there is no equilibrium (``T_ext > T_max``).
    """
    base = dict(material=str(material), r_c=float(r_c), T_ext=float(T_ext))
    try:
        e = equilibrium(r_c, T_ext, material=material, r_m=r_m)
    except NoEquilibriumError as err:
        return dict(base, valid=False, reason=str(err))
    p = e.profile(n)
    return dict(
        base,
        r_h=e.r_h,
        R_h=e.R_h,
        mu_c=e.mu_c,
        valid=e.valid,
        reason=e.reason,
        r=np.asarray(p.r),
        R=np.asarray(p.R),
        T_r=np.asarray(p.T_r),
        T_phi=np.asarray(p.T_phi),
        thickness=np.asarray(p.thickness),
        region=np.asarray(p.region),
    )


def hookean_mu_vs_rh(r_c, *, r_m=R_M, n=160):
    """Hookean ``mu_c(r_h)`` at fixed ``r_c`` (Eq. 18), ``r_h`` from just above ``r_c``
    (``T_ext -> T_max``) to the rest hole (``T_ext = 0``).

    Returns ``dict(r_c, r_h, mu_c, valid, r_h_rest, mu_rest)``; ``valid`` is the
    model's flag (False where the fold has ``R' >= 0``, not realizable).
    """
    r_h0 = hk.rest_hole(r_c)
    u = np.geomspace(1e-6, 1.0, n)[:-1]
    r_h = r_c + (r_h0 - r_c) * u
    mu, valid = np.empty(n), np.empty(n, bool)
    for i, x in enumerate(r_h):
        e = equilibrium_at_hole(r_c, float(x), material="hookean", r_m=r_m)
        mu[i], valid[i] = e.mu_c, e.valid
    # the rest state itself: T_ext = 0 exactly (at the rest hole, the computed
    # T_ext can round to -1e-16, which the at-hole view would flag as compression)
    e0 = equilibrium(r_c, 0.0, material="hookean", r_m=r_m)
    mu[-1], valid[-1] = e0.mu_c, e0.valid
    r_h = np.append(r_h, e0.r_h)
    return dict(r_c=float(r_c), r_h=r_h, mu_c=mu, valid=valid, r_h_rest=e0.r_h, mu_rest=e0.mu_c)


def general_mu_vs_rh(material, r_c, *, r_m=R_M, n=120):
    """``mu_c(r_h)`` at fixed ``r_c`` for a shooting material, from a batch sweep of
    ``T_ext`` over ``[0, T_max)`` (``r_h`` falls from the rest hole towards ``r_c``).

    Returns ``dict(r_c, r_h, mu_c, valid, r_h_rest, mu_rest)`` (valid states only,
    ordered by ``r_h``); an empty curve when ``r_c`` is beyond the material's limit.
    """
    from .batch import equilibrium_batch

    tm = _tmax_or_nan(r_c, material, r_m)
    empty = dict(r_c=float(r_c), r_h=np.array([]), mu_c=np.array([]), valid=np.array([], bool))
    if not math.isfinite(tm):
        return dict(empty, r_h_rest=math.nan, mu_rest=math.nan)
    u = np.geomspace(1e-6, 1.0, n)
    T = tm * (1.0 - u)
    T[-1] = 0.0
    d = equilibrium_batch(r_c, T, material=material, r_m=r_m)
    ok = d["valid"] & np.isfinite(d["mu_c"])
    r_h, mu = d["r_h"][ok], d["mu_c"][ok]
    order = np.argsort(r_h)
    rest = bool(ok[-1])
    return dict(
        r_c=float(r_c),
        r_h=r_h[order],
        mu_c=mu[order],
        valid=np.ones(order.size, bool),
        r_h_rest=float(d["r_h"][-1]) if rest else math.nan,
        mu_rest=float(d["mu_c"][-1]) if rest else math.nan,
    )


def mu_vs_rh(material, r_c, *, r_m=R_M):
    """``mu_c(r_h)`` for any material (Hookean: closed form with validity flags)."""
    if get_material(material).name == "hookean":
        return hookean_mu_vs_rh(r_c, r_m=r_m)
    return general_mu_vs_rh(material, r_c, r_m=r_m)


# ---------------------------------------------------------------- per paper figure


def fig06_data(tensions=TENSIONS, r_m=R_M):
    """Fig. 6: Hookean ``R_h(r_c)`` for several ``T_ext``."""
    return dict(
        material="hookean",
        r_m=r_m,
        curves=[rh_vs_rc("hookean", T, r_m=r_m) for T in tensions],
    )


def profiles_data(material="hookean", r_cs=PROFILE_RC, tensions=TENSIONS, r_m=R_M):
    """Figs. 7-9: profiles (``R``, tensions, thickness) for panels ``r_c`` x ``T_ext``."""
    return dict(
        material=material,
        r_m=r_m,
        panels=[
            dict(r_c=rc, states=[profile_state(material, rc, T, r_m=r_m) for T in tensions])
            for rc in r_cs
        ],
    )


fig07_data = fig08_data = fig09_data = profiles_data


def fig12_data(r_cs=FIG12_RC, r_m=R_M):
    """Fig. 12: Hookean ``mu_c(r_h)`` for several ``r_c``, with validity flags."""
    return dict(r_m=r_m, curves=[hookean_mu_vs_rh(rc, r_m=r_m) for rc in r_cs])


def models_profile_data(r_c, tensions=MODEL_TENSIONS, models=("hookean", "neo-hookean"), r_m=R_M):
    """Figs. 13 (``r_c = 0.5``), 14 (``r_c = 0.2``): ``R(r)`` of several models at
    each ``T_ext`` (one panel per tension)."""
    mats = dict(materials4())
    return dict(
        r_c=r_c,
        r_m=r_m,
        panels=[
            dict(
                T_ext=T,
                r_c=r_c,
                states={m: profile_state(mats.get(m, m), r_c, T, r_m=r_m) for m in models},
            )
            for T in tensions
        ],
    )


def fig13_data(r_m=R_M):
    return models_profile_data(0.5, r_m=r_m)


def fig14_data(r_m=R_M):
    return models_profile_data(0.2, r_m=r_m)


def fig15_data(r_m=R_M, T_ext=0.0):
    """Fig. 15: ``R_h(r_c)`` at ``T_ext = 0``, Hookean and neo-Hookean, and their
    relative difference on a common grid."""
    h = rh_vs_rc("hookean", T_ext, r_m=r_m)
    nh = rh_vs_rc("neo-hookean", T_ext, r_m=r_m)
    x = np.intersect1d(h["r_c"], nh["r_c"])
    Rh = np.interp(x, h["r_c"], h["R_h"])
    Rn = np.interp(x, nh["r_c"], nh["R_h"])
    return dict(T_ext=T_ext, r_m=r_m, hookean=h, neo=nh, r_c=x, rel_diff=(Rn - Rh) / Rh, R_h_hk=Rh)


def fig16_data(r_cs=FIG16_RC, r_m=R_M):
    """Fig. 16: ``mu_c(r_h)`` for several ``r_c``, Hookean and neo-Hookean."""
    return dict(
        r_m=r_m,
        hookean=[hookean_mu_vs_rh(rc, r_m=r_m) for rc in r_cs],
        neo=[general_mu_vs_rh("neo-hookean", rc, r_m=r_m) for rc in r_cs],
    )


def fig17_data(tensions=TENSIONS, mus=FIG17_MU, r_m=R_M, material="neo-hookean"):
    """Fig. 17: neo-Hookean ``R_h(r_c)`` at several ``T_ext`` (solid) and the
    stability limits ``mu_c = mu`` (dashed), with their crossings (release points)."""
    curves = [rh_vs_rc(material, T, r_m=r_m) for T in tensions]
    loci = [release_locus(material, mu, r_m=r_m) for mu in mus]
    cross = [
        dict(T_ext=c["T_ext"], mu=lo["mu"], point=crossings(lo, c["T_ext"]))
        for lo in loci
        for c in curves
        if c["T_ext"] > 0
    ]
    return dict(material=material, r_m=r_m, curves=curves, loci=loci, crossings=cross)


# ---------------------------------------------------------------------- extras


def materials_rh_data(tensions=(0.0, 0.10), r_m=R_M):
    """Extra: ``R_h(r_c)`` for the four materials, one panel per ``T_ext``."""
    return dict(
        r_m=r_m,
        panels=[
            dict(T_ext=T, curves={k: rh_vs_rc(m, T, r_m=r_m) for k, m in materials4()})
            for T in tensions
        ],
    )


def materials_mu_data(r_cs=(0.5, 0.3), r_m=R_M):
    """Extra: ``mu_c(r_h)`` for the four materials, one panel per ``r_c``."""
    return dict(
        r_m=r_m,
        panels=[
            dict(r_c=rc, curves={k: mu_vs_rh(m, rc, r_m=r_m) for k, m in materials4()})
            for rc in r_cs
        ],
    )


def materials_release_data(mus=(0.6, 1.1), r_m=R_M, n=60):
    """Extra: release tension ``T_release(r_c)`` (``mu_c = mu_s``) for the four
    materials and the largest tension a fold carries, ``T_max(r_c)``."""
    from .batch import equilibrium_batch

    out = dict(r_m=r_m, mus=mus, release={}, tmax={})
    r_c = np.linspace(0.05, 0.95, n)
    for k, m in materials4():
        tm = equilibrium_batch(r_c, 0.0, material=m, r_m=r_m)["T_max"]
        ok = np.isfinite(tm) & within_limit(m, r_c)
        out["tmax"][k] = dict(r_c=r_c[ok], T_max=tm[ok])
        out["release"][k] = [release_locus(m, mu, r_m=r_m, n=n, lo=0.05, hi=0.95) for mu in mus]
    return out


def materials_profile_data(r_cs=(0.5, 0.3), T_ext=0.10, r_m=R_M):
    """Extra: ``R(r)`` for the four materials (like Figs. 13/14 (b))."""
    return dict(
        T_ext=T_ext,
        r_m=r_m,
        panels=[
            dict(
                r_c=rc,
                T_ext=T_ext,
                states={k: profile_state(m, rc, T_ext, r_m=r_m) for k, m in materials4()},
            )
            for rc in r_cs
        ],
    )


def default_scene_path() -> Path:
    return Path(__file__).resolve().parents[1] / "scenarios" / SCENE


def timeline_data(scene_path=None):
    """Extra: a simulated push (default ``scenarios/classic_quarter.toml``) as arrays.

    Returns ``dict(name, material, mu_s, mu_k, t, T_ext, r_c, mu_c, phase, events,
    push_t, push_T, stop_reason)``. ``mu_c`` is ``nan`` after ejection (no pocket):
    drawing skips those rows.
    """
    from .scene import load_scene
    from .simulate import simulate

    sc = load_scene(scene_path or default_scene_path())
    res = simulate(sc)
    rows = res.rows

    def col(k):
        return np.array([np.nan if r[k] is None else r[k] for r in rows], dtype=float)

    bp = sc.push.breakpoints()
    return dict(
        name=sc.name,
        material=repr(sc.material),
        r_c0=sc.r_c,
        mu_s=sc.mu_s,
        mu_k=sc.mu_k,
        t=col("t_s"),
        T_ext=col("T_ext_T0"),
        r_c=col("r_c"),
        mu_c=col("mu_c"),
        phase=np.array([r["phase"] for r in rows]),
        events=[e.as_dict() for e in res.events],
        push_t=np.array(bp),
        push_T=np.array([sc.push.T_ext(t) for t in bp]),
        stop_reason=res.stop_reason,
    )


# ============================================================================ drawing


def _figure(nrows=1, ncols=1, size=(6.4, 4.8), **kw):
    """A Figure on the Agg canvas (no pyplot, no global state) and its axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axs


def _caption(fig, text):
    """A caption line under the axes naming the paper figure."""
    fig.get_layout_engine().set(rect=(0, 0.05, 1, 0.95))
    fig.text(0.5, 0.01, text, ha="center", va="bottom", fontsize=8, style="italic")


def _save(fig, path) -> Path:
    """Write to a temporary name in the same folder, then ``os.replace`` into place."""
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.tmp{path.suffix}")
    try:
        fig.savefig(tmp, dpi=120)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return path


def _runs(mask):
    """``(start, stop)`` of the maximal runs of equal values in a bool array."""
    mask = np.asarray(mask, bool)
    if mask.size == 0:
        return []
    cut = np.flatnonzero(mask[1:] != mask[:-1]) + 1
    edges = np.concatenate([[0], cut, [mask.size]])
    return list(zip(edges[:-1], edges[1:], strict=True))


def plot_validity(ax, x, y, valid, label=None, **kw):
    """Solid where ``valid``, dashed where not (joined at the change); points with
    non-finite ``y`` are left out. Returns the lines drawn."""
    x, y, valid = np.asarray(x), np.asarray(y), np.asarray(valid, bool)
    fin = np.isfinite(y)
    x, y, valid = x[fin], y[fin], valid[fin]
    lines, labelled = [], False
    for a, b in _runs(valid):
        lo = max(a - 1, 0)  # overlap one point so the line has no gap
        (ln,) = ax.plot(x[lo:b], y[lo:b], ls="-" if valid[a] else "--", **kw)
        if valid[a] and not labelled:
            ln.set_label(label)
            labelled = True
        lines.append(ln)
    return lines


def _tension_colors(tensions):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    top = max(max(tensions), 1e-9)
    return {T: cmap(0.85 * T / top) for T in tensions}


def _rc_colors(r_cs):
    from matplotlib import colormaps

    cmap = colormaps["plasma"]
    lo, hi = min(r_cs), max(r_cs)
    return {rc: cmap(0.85 * (rc - lo) / max(hi - lo, 1e-9)) for rc in r_cs}


def _T_label(T):
    return rf"$T_{{ext}} = {T:.2f}\,T_0$"


def _z(model):
    """Drawing order: thin lines over thick ones."""
    return 4.0 - MODEL_LW[model]


def _rh_curve(ax, c, color, label, lw=1.6, ls="-", z=2.0):
    """A ``R_h(r_c)`` curve, closed at ``(r_c_end, 1)`` where it reaches the limit."""
    x, y = c["r_c"], c["R_h"]
    if math.isfinite(c["r_c_end"]):
        x, y = np.append(x, c["r_c_end"]), np.append(y, 1.0)
        ax.plot([c["r_c_end"]], [1.0], "o", color=color, ms=4, zorder=z)
    ax.plot(x, y, color=color, lw=lw, ls=ls, label=label, zorder=z)


def _rh_axes(ax):
    ax.set(
        xlim=(0, 1),
        ylim=(0, 1.05),
        xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        ylabel=r"$R_h/R_c$",
    )
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.grid(alpha=0.3)


def _end_marker_legend(ax):
    ax.plot([], [], "o", color="0.3", ms=4, label=r"$R_h = 1$: fold vanishes ($T_{ext} = T_{max}$)")


def build_fig06(d):
    fig, axs = _figure(size=(6.6, 5.0))
    ax = axs[0, 0]
    Ts = [c["T_ext"] for c in d["curves"]]
    col = _tension_colors(Ts)
    for c in d["curves"]:
        _rh_curve(ax, c, col[c["T_ext"]], _T_label(c["T_ext"]))
    _rh_axes(ax)
    _end_marker_legend(ax)
    R05 = hk.rest_hole(0.5)
    ax.plot([0.5], [R05], "x", color="tab:red", ms=7, label="paper: $R_h = 0.77$ at $r_c = 0.5$")
    ax.set_title(r"Hole radius vs $r_c$ (Hookean)")
    ax.legend(fontsize=8, loc="lower right")
    _caption(
        fig,
        f"cf. paper Fig. 6: Hookean model, r_m = {d['r_m']:g}; curves end where R_h = 1 "
        "(1/r_c = stretch on the coin)",
    )
    return fig


def _mark_regions(ax, r_c, y_text):
    ax.axvline(r_c, color="0.5", lw=0.8, ls=":")
    kw = dict(va="top", fontsize=7, color="0.3")
    ax.text(r_c / 2, y_text, "region 1\n(on coin)", ha="center", **kw)
    ax.text(
        r_c + 0.015,
        y_text,
        r"$r_c$: regions 2 | 3" + "\n(split at the hole " + r"$\circ$)",
        ha="left",
        **kw,
    )


def _by_region(ax, s, key, color, label=None, **kw):
    """Plot ``s[key]`` against ``r`` region by region (jumps at ``r_c`` stay jumps)."""
    first = True
    for reg in (1, 2, 3):
        m = s["region"] == reg
        y = s[key][m]
        fin = np.isfinite(y)
        ax.plot(s["r"][m][fin], y[fin], color=color, label=label if first else None, **kw)
        first = False


def _hole_marker(ax, s, key, color):
    i = np.flatnonzero(s["region"] == 3)[0]
    ax.plot([s["r"][i]], [s[key][i]], "o", color=color, ms=3.5, mfc="white")


def _drawn(states):
    return [s for s in states if "r" in s and s["valid"]]


def _skipped_note(ax, states):
    bad = [s for s in states if "r" not in s or not s["valid"]]
    if bad:
        txt = "not shown (no realizable state): " + ", ".join(
            f"{s.get('material', '')} {s['T_ext']:.2f} T0" for s in bad
        )
        ax.text(0.98, 0.02, txt, transform=ax.transAxes, ha="right", fontsize=7, color="0.4")


def _top(states, keys, floor=0.0):
    vals = [np.nanmax(s[k]) for s in _drawn(states) for k in keys]
    return 1.12 * max(vals + [floor])


def _profile_figure(d, key, ylabel, title, caption, second=None, legend_loc="best"):
    fig, axs = _figure(1, 2, size=(11, 4.9))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        Ts = [s["T_ext"] for s in pan["states"]]
        col = _tension_colors(Ts)
        for s in _drawn(pan["states"]):
            _by_region(ax, s, key, col[s["T_ext"]], _T_label(s["T_ext"]), lw=1.5)
            if second:
                _by_region(ax, s, second, col[s["T_ext"]], lw=1.2, ls="--")
            _hole_marker(ax, s, key, col[s["T_ext"]])
        top = _top(pan["states"], [key] + ([second] if second else []))
        ax.set(xlim=(0, d["r_m"]), ylim=(0, top), xlabel=r"$r/R_c$ (undeformed radius)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"({'ab'[k]}) $r_c = {pan['r_c']:g}$", fontsize=11)
        _mark_regions(ax, pan["r_c"], top * 0.985)
        ax.grid(alpha=0.3)
        ax.plot([], [], "o", color="0.3", ms=3.5, mfc="white", label=r"hole $r_h$")
        if second:
            ax.plot([], [], color="0.3", ls="-", label=r"$|T_r|$ (solid)")
            ax.plot([], [], color="0.3", ls="--", label=r"$|T_\phi|$ (dashed)")
        ax.legend(fontsize=7.5, loc=legend_loc)
        _skipped_note(ax, pan["states"])
    fig.suptitle(title, fontsize=11)
    _caption(fig, caption)
    return fig


def build_fig07(d):
    fig = _profile_figure(
        d,
        "R",
        r"$R/R_c$ (deformed radius)",
        "Deformation $R(r)$ in all three regions (Hookean)",
        f"cf. paper Fig. 7: Hookean model, r_m = {d['r_m']:g}; region 1 on the coin, "
        "region 2 folded back under it (R' < 0), region 3 out to the rim",
        legend_loc="lower right",
    )
    return fig


def build_fig08(d):
    fig = _profile_figure(
        d,
        "T_r",
        r"tension per deformed length $/\,T_0$",
        r"Radial $|T_r|$ and tangential $|T_\phi|$ tensions (Hookean)",
        f"cf. paper Fig. 8: Hookean model, r_m = {d['r_m']:g}; magnitudes, T0 = 4 G h0; "
        "T_r vanishes at the hole and equals T_ext at the rim",
        second="T_phi",
        legend_loc="upper right",
    )
    return fig


def build_fig09(d):
    fig = _profile_figure(
        d,
        "thickness",
        r"$h/h_0$ (sheet thickness)",
        "Thickness of the sheet (Hookean)",
        f"cf. paper Fig. 9: Hookean model, r_m = {d['r_m']:g}; h/h0 = r/(s R' R): "
        "jumps at the coin edge, continuous at the hole",
        legend_loc="lower right",
    )
    return fig


def _mu_axes(ax, ymax=MU_YMAX):
    ax.set(xlim=(0, 1), ylim=(0, ymax), xlabel=r"$r_h$  ($r_h/R_c$, undeformed hole radius)")
    ax.set_ylabel(r"$\mu_c$ (critical friction coefficient)")
    ax.grid(alpha=0.3)


def _mu_curve(ax, c, color, label, lw=1.6, rest=True, z=2.0):
    plot_validity(ax, c["r_h"], c["mu_c"], c["valid"], label=label, color=color, lw=lw, zorder=z)
    if rest and math.isfinite(c["r_h_rest"]):
        ax.plot([c["r_h_rest"]], [c["mu_rest"]], "o", color=color, ms=4, zorder=z)


def _outside_legend(ax, **kw):
    ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, **kw)


def build_fig12(d):
    fig, axs = _figure(size=(8.4, 5.0))
    ax = axs[0, 0]
    col = _rc_colors([c["r_c"] for c in d["curves"]])
    for c in d["curves"]:
        _mu_curve(ax, c, col[c["r_c"]], rf"$r_c = {c['r_c']:g}$")
    _mu_axes(ax)
    ax.plot([], [], "--", color="0.3", label="not realizable\n" + r"($R' \geq 0$ in region 2)")
    ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
    mu06 = hk.mu_c(0.5, 0.6)
    ax.plot(
        [0.6], [mu06], "x", color="tab:red", ms=7, label="paper: $\\mu_c = 0.804$\nat $r_h = 0.6$"
    )
    ax.set_title(r"Critical friction $\mu_c$ vs hole radius (Hookean, Eq. 18)")
    _outside_legend(ax)
    _caption(
        fig,
        f"cf. paper Fig. 12: Hookean model, r_m = {d['r_m']:g}; r_h runs from r_c "
        "(T_ext -> T_max) to the rest hole (T_ext = 0); smaller r_h = larger T_ext",
    )
    return fig


def _models_profile_figure(d, models, title, caption, panel_title):
    """Two panels of ``R(r)``, one curve per model; ``panel_title(panel)`` names each."""
    fig, axs = _figure(1, 2, size=(11, 4.9))
    top = max(_top(list(p["states"].values()), ["R"], 1.2) for p in d["panels"])
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for m in models:
            s = pan["states"][m]
            if "r" not in s or not s["valid"]:
                continue
            _by_region(ax, s, "R", MODEL_COLOR[m], MODEL_LABEL[m], lw=MODEL_LW[m], zorder=_z(m))
            _hole_marker(ax, s, "R", MODEL_COLOR[m])
        ax.set(
            xlim=(0, d["r_m"]),
            ylim=(0, top),
            xlabel=r"$r/R_c$ (undeformed radius)",
            ylabel=r"$R/R_c$ (deformed radius)",
        )
        ax.set_title(f"({'ab'[k]}) {panel_title(pan)}", fontsize=11)
        _mark_regions(ax, pan["r_c"], top * 0.985)
        ax.plot([], [], "o", color="0.3", ms=3.5, mfc="white", label=r"hole $r_h$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
        _skipped_note(ax, list(pan["states"].values()))
    fig.suptitle(title)
    _caption(fig, caption)
    return fig


def _build_models_profiles(d, fignum):
    fig = _models_profile_figure(
        d,
        ("hookean", "neo-hookean"),
        f"Deformation $R(r)$, $r_c = {d['r_c']:g}$: Hookean vs neo-Hookean",
        f"cf. paper Fig. {fignum}: Hookean and neo-Hookean models, r_c = {d['r_c']:g}, "
        f"r_m = {d['r_m']:g}; (a) T_ext = 0, (b) T_ext = 0.10 T0",
        lambda pan: _T_label(pan["T_ext"]),
    )
    return fig


def build_fig13(d):
    return _build_models_profiles(d, 13)


def build_fig14(d):
    return _build_models_profiles(d, 14)


def build_fig15(d):
    fig, axs = _figure(2, 1, size=(6.6, 6.2), sharex=True, height_ratios=(3, 1.2))
    ax, ax2 = axs[0, 0], axs[1, 0]
    for a in (ax, ax2):
        a.axvspan(0.2, 0.5, color="gold", alpha=0.15, lw=0)
    _rh_curve(ax, d["hookean"], MODEL_COLOR["hookean"], "Hookean")
    _rh_curve(ax, d["neo"], MODEL_COLOR["neo-hookean"], "neo-Hookean")
    _rh_axes(ax)
    ax.set_xlabel(None)
    ax.text(0.35, 0.05, "CTRT range\n" + r"$0.2 < r_c < 0.5$", ha="center", fontsize=8)
    ax.set_title(rf"Hole radius vs $r_c$ at {_T_label(d['T_ext'])}: both models")
    ax.legend(fontsize=9, loc="upper left")
    ax2.plot(d["r_c"], 100 * d["rel_diff"], color="tab:red", label="neo-Hookean vs Hookean")
    ax2.axhline(0, color="0.5", lw=0.8)
    ax2.axhline(-20, color="0.5", lw=0.8, ls=":", label=r"$-20\,\%$ (paper: $< 20\,\%$)")
    ax2.legend(fontsize=7.5, loc="lower right")
    ax2.set(
        xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        ylabel="(neo-H. - H.)/H.\n" + r"of $R_h$ (%)",
    )
    ax2.grid(alpha=0.3)
    rd = np.abs(d["rel_diff"])
    big = d["r_c"][rd > 0.2]
    _caption(
        fig,
        f"cf. paper Fig. 15: T_ext = 0, r_m = {d['r_m']:g}; |difference| "
        f"{100 * rd[d['r_c'] >= 0.2].max():.0f} % at most for r_c >= 0.2"
        + (f", > 20 % only below r_c = {big.max():.2f}" if big.size else ""),
    )
    return fig


def build_fig16(d):
    fig, axs = _figure(size=(8.4, 5.0))
    ax = axs[0, 0]
    col = _rc_colors([c["r_c"] for c in d["neo"]])
    for ch, cn in zip(d["hookean"], d["neo"], strict=True):
        _mu_curve(ax, cn, col[cn["r_c"]], rf"$r_c = {cn['r_c']:g}$", lw=2.4)
        _mu_curve(ax, ch, col[ch["r_c"]], None, lw=1.0)
    _mu_axes(ax)
    ax.plot([], [], "-", color="0.3", lw=2.4, label="neo-Hookean")
    ax.plot([], [], "-", color="0.3", lw=1.0, label="Hookean")
    ax.plot([], [], "--", color="0.3", lw=1.0, label="Hookean, not\nrealizable")
    ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
    ax.set_title(r"Critical friction $\mu_c$ vs hole radius: both models")
    _outside_legend(ax)
    _caption(
        fig,
        f"cf. paper Fig. 16 (compare Fig. 12): Hookean (thin) and neo-Hookean (thick), "
        f"r_m = {d['r_m']:g}",
    )
    return fig


def build_fig17(d):
    fig, axs = _figure(size=(8.6, 5.2))
    ax = axs[0, 0]
    col = _tension_colors([c["T_ext"] for c in d["curves"]])
    for c in d["curves"]:
        _rh_curve(ax, c, col[c["T_ext"]], _T_label(c["T_ext"]))
    greys = ("0.6", "0.35", "0.05")
    for lo, g in zip(d["loci"], greys, strict=False):
        ax.plot(
            lo["r_c"],
            lo["R_h"],
            "--",
            color=g,
            lw=1.4,
            label=rf"stability limit, $\mu = {lo['mu']:g}$",
        )
    pts = [c["point"] for c in d["crossings"] if c["point"]]
    if pts:
        ax.plot(*zip(*pts, strict=True), "x", color="tab:red", ms=6, label="release point")
    _rh_axes(ax)
    _end_marker_legend(ax)
    ax.set_title(r"Neo-Hookean hole radius and the stability limit $\mu_c = \mu$")
    _outside_legend(ax)
    _caption(
        fig,
        f"cf. paper Fig. 17: neo-Hookean, r_m = {d['r_m']:g}; solid: R_h at fixed T_ext; "
        "dashed: states with mu_c = mu; the coin is released where they cross",
    )
    return fig


def build_materials_rh(d):
    fig, axs = _figure(1, 2, size=(11, 4.8))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for key, c in pan["curves"].items():
            _rh_curve(ax, c, MODEL_COLOR[key], MODEL_LABEL[key], lw=MODEL_LW[key], z=_z(key))
        _rh_axes(ax)
        _end_marker_legend(ax)
        ax.set_title(f"({'ab'[k]}) {_T_label(pan['T_ext'])}", fontsize=11)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Hole radius vs $r_c$: four materials")
    _caption(
        fig,
        f"extra (cf. paper Figs. 6, 15, 17): r_m = {d['r_m']:g}; the Gent curves start where "
        "the stretch 1/r_c on the coin comes within its locking limit",
    )
    return fig


def build_materials_mu(d):
    fig, axs = _figure(1, 2, size=(11, 4.8))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for key, c in pan["curves"].items():
            _mu_curve(ax, c, MODEL_COLOR[key], MODEL_LABEL[key], lw=MODEL_LW[key], z=_z(key))
        _mu_axes(ax)
        ax.set_xlim(pan["r_c"] - 0.02, 1.0)
        ax.plot([], [], "--", color="0.3", label=r"Hookean, not realizable")
        ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
        ax.set_title(f"({'ab'[k]}) $r_c = {pan['r_c']:g}$", fontsize=11)
        ax.legend(fontsize=8, loc="upper right")
    fig.suptitle(r"Critical friction $\mu_c$ vs hole radius: four materials")
    _caption(
        fig,
        f"extra (cf. paper Fig. 16): r_m = {d['r_m']:g}; r_h runs from r_c (T_ext -> T_max) "
        "to the rest hole (T_ext = 0)",
    )
    return fig


def build_materials_release(d):
    fig, axs = _figure(1, len(d["mus"]), size=(11, 4.8), sharey=True)
    for k, (ax, mu) in enumerate(zip(axs[0], d["mus"], strict=True)):
        for key, _ in materials4():
            tm = d["tmax"][key]
            ax.plot(tm["r_c"], tm["T_max"], ":", color=MODEL_COLOR[key], lw=1.2)
            lo = d["release"][key][k]
            ax.plot(
                lo["r_c"],
                lo["T_release"],
                "-",
                color=MODEL_COLOR[key],
                lw=MODEL_LW[key],
                label=MODEL_LABEL[key],
            )
        ax.plot([], [], ":", color="0.3", label=r"$T_{max}$: fold vanishes (ejection)")
        ax.set(
            xlim=(0, 1),
            ylim=(0, 0.45),
            xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        )
        ax.set_title(rf"({'ab'[k]}) release at $\mu_c = \mu_s = {mu:g}$", fontsize=11)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    for ax in axs[0]:
        ax.set_ylabel(r"$T_{ext}/T_0$ (edge tension)")
    fig.suptitle("Edge tension at which the coin starts to slip, and the largest a fold carries")
    _caption(
        fig,
        f"extra: release tension (solid) and T_max (dotted), r_m = {d['r_m']:g}; a solid "
        "curve stops where the pocket cannot hold even at rest (or, Hookean, is not realizable)",
    )
    return fig


def build_materials_profiles(d):
    fig = _models_profile_figure(
        d,
        [k for k, _ in materials4()],
        rf"Deformation $R(r)$ at {_T_label(d['T_ext'])}: four materials",
        f"extra (cf. paper Figs. 13/14 (b)): T_ext = {d['T_ext']:.2f} T0, r_m = {d['r_m']:g}",
        lambda pan: f"$r_c = {pan['r_c']:g}$",
    )
    return fig


_EVENT_COLOR = {
    "slip_start": "tab:red",
    "ejection": "black",
    "restick": "tab:green",
    "back_slip": "tab:brown",
}


def build_timeline(d):
    fig = _figure(size=(12, 7.6))[0]
    fig.clear()
    axd = fig.subplot_mosaic([["T", "casc"], ["rc", "casc"], ["mu", "casc"]], width_ratios=(2.1, 1))
    aT, ar, am, ac = axd["T"], axd["rc"], axd["mu"], axd["casc"]
    ar.sharex(aT)
    am.sharex(aT)
    for ax in (aT, ar):
        ax.tick_params(labelbottom=False)
    t = d["t"]
    t_end = max(float(d["push_t"][-1]), float(np.nanmax(t)))
    aT.plot(d["push_t"], d["push_T"], ":", color="0.5", lw=1.2, label="push as scheduled")
    aT.plot(t, d["T_ext"], color="tab:blue", lw=1.8, label="simulated")
    aT.set_ylabel(r"$T_{ext}/T_0$ (edge tension)")
    live = np.isfinite(d["r_c"])
    ar.plot(t[live], d["r_c"][live], color="tab:purple", lw=1.8, label=r"$r_c$")
    ar.set_ylabel(r"$r_c$ (material radius at coin edge)")
    fin = np.isfinite(d["mu_c"])
    mu_lines = dict(
        s=dict(y=d["mu_s"], color="tab:red", ls="--", lw=1.2, label=rf"$\mu_s = {d['mu_s']:g}$"),
        k=dict(y=d["mu_k"], color="tab:orange", ls="-.", lw=1.2, label=rf"$\mu_k = {d['mu_k']:g}$"),
    )
    am.plot(t[fin], d["mu_c"][fin], color="tab:green", lw=1.8, label=r"$\mu_c$ (required)")
    for kw in mu_lines.values():
        am.axhline(**kw)
    am.set(ylim=(0, 2.2 * d["mu_s"]), ylabel=r"$\mu_c$ (critical friction)", xlabel=r"$t$ (s)")
    ej = [ev for ev in d["events"] if ev["kind"] == "ejection"]
    for i, ev in enumerate(d["events"]):
        c = _EVENT_COLOR.get(ev["kind"], "0.3")
        for ax in (aT, ar, am):
            ax.axvline(ev["t"], color=c, lw=1.0, ls=(0, (4, 2 + 2 * i)), alpha=0.8)
        side = "right" if i % 2 == 0 else "left"
        ar.text(
            ev["t"] + (-0.01 if side == "right" else 0.01) * t_end,
            0.95 - 0.3 * (i // 2),
            f"{ev['kind'].replace('_', ' ')}\nt = {ev['t']:.4f} s\n"
            + rf"$T_{{ext}}$ = {ev['T_ext']:.4f} $T_0$"
            + f"\n$r_c$ = {ev['r_c']:.4f}",
            transform=ar.get_xaxis_transform(),
            ha=side,
            va="top",
            fontsize=7.5,
            color=c,
        )
    for ax in (aT, ar, am):
        if ej:
            ax.axvspan(ej[0]["t"], t_end, color="0.85", alpha=0.5, lw=0)
        ax.grid(alpha=0.3)
        ax.set_xlim(0, t_end)
        ax.legend(fontsize=7.5, loc="upper left")
    if ej:
        ar.text(
            0.5 * (ej[0]["t"] + t_end),
            0.35,
            "coin ejected:\nno pocket",
            transform=ar.get_xaxis_transform(),
            ha="center",
            fontsize=8,
            color="0.35",
        )
    # the slip itself: mu_c against r_c while the rubber slides round the edge
    slip = (d["phase"] == "slip") & fin
    if slip.any():
        ac.plot(
            d["r_c"][slip],
            d["mu_c"][slip],
            ".-",
            color="tab:green",
            lw=1.4,
            ms=3,
            label=r"$\mu_c$ during slip",
        )
        for kw in mu_lines.values():
            ac.axhline(**kw)
        if ej:
            ac.axvline(
                ej[0]["r_c"],
                color="black",
                lw=1.0,
                ls=(0, (4, 2)),
                label=r"ejection: $T_{ext} = T_{max}(r_c)$",
            )
        frozen = np.ptp(t[slip]) < 1e-9
        ac.set_title(
            "the slip cascade"
            + (
                f"\n(quasi-static, at frozen $T_{{ext}}$ = {d['T_ext'][slip][0]:.4f} $T_0$)"
                if frozen
                else ""
            ),
            fontsize=10,
        )
        ac.set(
            xlabel=r"$r_c$ (material radius at coin edge)",
            ylabel=r"$\mu_c$",
            ylim=(0, 1.08 * np.nanmax(d["mu_c"][slip])),
        )
        ac.legend(fontsize=7.5, loc="upper left")
        ac.grid(alpha=0.3)
    else:
        ac.axis("off")
        ac.text(0.5, 0.5, "no slip in this push", ha="center", transform=ac.transAxes)
    fig.suptitle(f"Simulated push: {d['name']} ({d['material']}, $r_c$ = {d['r_c0']:g} at rest)")
    _caption(
        fig,
        f"extra: simulated push of scenarios/{SCENE}; outcome: {d['stop_reason']}; "
        "once slipping, mu_c only grows (no re-stick at mu_k)",
    )
    return fig


# ============================================================================ the set

FIGURES = {
    "fig06_Rh_vs_rc": (fig06_data, build_fig06),
    "fig07_R_profiles": (profiles_data, build_fig07),
    "fig08_tensions": (profiles_data, build_fig08),
    "fig09_thickness": (profiles_data, build_fig09),
    "fig12_mu_vs_rh_hookean": (fig12_data, build_fig12),
    "fig13_R_models_rc05": (fig13_data, build_fig13),
    "fig14_R_models_rc02": (fig14_data, build_fig14),
    "fig15_Rh_vs_rc_models": (fig15_data, build_fig15),
    "fig16_mu_vs_rh_models": (fig16_data, build_fig16),
    "fig17_Rh_vs_rc_stability": (fig17_data, build_fig17),
    "extra_materials_Rh_vs_rc": (materials_rh_data, build_materials_rh),
    "extra_materials_mu_vs_rh": (materials_mu_data, build_materials_mu),
    "extra_materials_release": (materials_release_data, build_materials_release),
    "extra_materials_R_profiles": (materials_profile_data, build_materials_profiles),
    "extra_timeline_classic_quarter": (timeline_data, build_timeline),
}


def make_figures(out, names=None, log=None, on_error=None) -> list[Path]:
    """Write the figures ``names`` (default: all of :data:`FIGURES`) as ``out/NAME.png``;
    returns the paths written. Data shared by several figures is computed once.

    A model failure (:class:`CtrtError`) in one figure is passed to ``on_error(name,
    err)`` and the others are still made; without ``on_error`` it is raised.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cache: dict = {}
    written = []
    for name in names or FIGURES:
        data_fn, build_fn = FIGURES[name]
        try:
            if data_fn not in cache:
                cache[data_fn] = data_fn()
            p = _save(build_fn(cache[data_fn]), out / f"{name}.png")
        except CtrtError as err:
            if on_error is None:
                raise
            on_error(name, err)
            continue
        written.append(p)
        if log:
            log(p)
    return written


def main(args) -> int:
    """``ctrt-sim figures [--out DIR]``: write the set, print each path written.
    Returns 0, or 1 if a figure could not be made (the others are still written)."""
    out = Path(getattr(args, "out", None) or "outputs/figures")
    failed = []

    def on_error(name, err):
        failed.append(name)
        print(f"ctrt-sim: error: figure {name}: {err}", file=sys.stderr)

    t0 = time.perf_counter()
    paths = make_figures(out, log=lambda p: print(p, flush=True), on_error=on_error)
    print(f"{len(paths)} figures in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 1 if failed else 0
