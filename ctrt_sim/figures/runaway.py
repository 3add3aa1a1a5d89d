"""Where is the release a runaway? The sign of ``d mu_c / d r_c`` at fixed ``T_ext``.

The paper (Sect. 2.1.2) argues the loss of stability is subcritical: once the
rubber slips, ``r_c`` grows and the pocket needs even more friction, so the slip
feeds itself. That holds where ``mu_c`` rises with ``r_c`` at the frozen edge
tension. Where it falls (strain-stiffening sheets at strong stretch) a slip
lowers the friction the pocket needs: the rubber re-sticks, or with
``mu_k = mu_s`` creeps while the push rises. This figure maps the two regions
over ``(r_c, T_ext)`` for each material, with the release tensions of two
friction coefficients (where slip starts in practice) and the trick's range.
"""

from __future__ import annotations

import numpy as np

from .._checks import R_M_DEFAULT
from ..model.batch import equilibrium_batch, release_tension_batch
from ..model.catalog import get_material, label, shipped
from ..output._mpl import caption, figure

RELEASE_MU = (0.6, 1.1)  # 1.1: latex on aluminium (paper ref. 16)
TRICK_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
T_TOP = 0.4  # T_ext axis (T0)
TMAX_LABEL = r"$T_{max}(r_c)$: no fold above it (grey)"


def _release_label(mu):
    return rf"release tension, $\mu_s$ = {mu:g}"


def slope_map(model, params, r_c, s, r_m=R_M_DEFAULT):
    """``mu_c`` and ``d mu_c/d r_c`` (at fixed ``T_ext``) over the fold's whole domain.

    The grid is ``r_c`` (columns) by ``s = T_ext / T_max(r_c)`` (rows), so it fills the
    region ``0 <= T_ext < T_max`` exactly; all states are solved in one batch. The
    slope at fixed ``T_ext`` is ``d mu/d r_c - (d mu/d s) (s T_max'/T_max)``.

    Returns ``dict(T, mu_c, slope, T_max)`` (``T`` the grid's tensions), ``nan`` where
    a state is not realizable or beyond the material's limit.

    Parameters
    ----------
    model : str
        A catalogue name.
    params : dict
        Its parameters.
    r_c : ndarray
        Material radii (columns).
    s : ndarray
        ``T_ext / T_max`` in ``[0, 1)`` (rows).
    r_m : float
        The held edge.
    """
    mat = get_material(model, **params)
    tmax = np.full(len(r_c), np.nan)
    ok = mat.top_within_limit(r_c)
    if ok.any():
        tmax[ok] = equilibrium_batch(r_c[ok], 0.0, material=mat, r_m=r_m)["T_max"]
    R, S = np.meshgrid(r_c, s)
    T = S * tmax[None, :]
    mu = np.full(R.shape, np.nan)
    live = np.isfinite(T)
    if live.any():
        d = equilibrium_batch(R[live], T[live], material=mat, r_m=r_m)
        mu[live] = np.where(d["valid"], d["mu_c"], np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        dmu_dr = np.gradient(mu, r_c, axis=1)
        dmu_ds = np.gradient(mu, s, axis=0)
        dlog_tmax = np.gradient(np.log(tmax), r_c)
        slope = dmu_dr - dmu_ds * S * dlog_tmax[None, :]
    return dict(T=T, mu_c=mu, slope=slope, T_max=tmax)


def runaway_data(n_r: int = 72, n_s: int = 36, r_m: float = R_M_DEFAULT) -> dict:
    """The data of the runaway figure for the four materials.

    Returns ``dict(r_c, s, panels, r_m)``; each panel ``dict(model, params, r_c, T, mu_c,
    slope, T_max, lock, release, boundary_at_rest)`` (its own ``r_c`` grid includes
    the locking limit): ``lock`` the smallest ``r_c`` the
    material can take (None: no limit), ``release`` maps each friction of
    :data:`RELEASE_MU` to the release tension against ``r_c`` (``nan`` where the pocket
    cannot hold at rest) and ``boundary_at_rest`` is the largest ``r_c`` where ``mu_c``
    falls with ``r_c`` at ``T_ext = 0`` (None where it never falls).

    Parameters
    ----------
    n_r, n_s : int
        Grid size along ``r_c`` and ``T_ext / T_max``.
    r_m : float
        The held edge.
    """
    grid = np.linspace(0.05, 0.95, n_r)
    s = np.linspace(0.0, 0.995, n_s)
    panels = []
    for mat in shipped():
        model, params = mat.name, mat.params()
        lock = mat.lock_r_c()
        r_c = grid if lock is None else np.union1d(grid, [lock * (1 + 1e-6)])
        d = slope_map(model, params, r_c, s, r_m)
        ok = mat.top_within_limit(r_c)
        rel = np.full((len(RELEASE_MU), len(r_c)), np.nan)
        if ok.any():  # every friction in one batch
            rel[:, ok] = release_tension_batch(
                r_c[ok][None, :], np.asarray(RELEASE_MU)[:, None], material=mat, r_m=r_m
            )["T_release"]
        rel = dict(zip(RELEASE_MU, rel, strict=True))
        falling = r_c[np.nan_to_num(d["slope"][0], nan=1.0) < 0]
        panels.append(
            dict(
                model=model,
                params=params,
                r_c=r_c,
                lock=lock,
                release=rel,
                boundary_at_rest=float(falling.max()) if falling.size else None,
                **d,
            )
        )
    return dict(r_c=grid, s=s, panels=panels, r_m=r_m)


def _panel(ax, d, p):
    from matplotlib.colors import ListedColormap

    r_c = p["r_c"]
    R = np.broadcast_to(r_c, p["T"].shape)
    T = np.nan_to_num(p["T"], nan=0.0)
    ax.set_facecolor("0.85")  # no fold: above T_max
    sign = np.where(np.isfinite(p["slope"]), np.sign(p["slope"]), np.nan)
    ax.contourf(R, T, sign, levels=[-1.5, 0.0, 1.5], cmap=ListedColormap(["#9ecae1", "#fc9272"]))
    if np.nanmin(sign) < 0 < np.nanmax(sign):
        ax.contour(
            R, T, np.nan_to_num(p["slope"], nan=1.0), levels=[0.0], colors="#08306b", linewidths=1.2
        )
    bad = np.isnan(p["mu_c"]) & np.isfinite(p["T"])
    if bad.any():  # folds that exist in the model but are not realizable (Hookean)
        ax.contourf(R, T, bad.astype(float), levels=[0.5, 1.5], colors=["white"], hatches=["xxx"])
    fin = np.isfinite(p["T_max"])
    ax.plot(r_c[fin], p["T_max"][fin], color="black", lw=1.2, label=TMAX_LABEL)
    for mu, ls in zip(RELEASE_MU, ("--", ":"), strict=True):
        rel = p["release"][mu]
        ok = np.isfinite(rel)  # none where the pocket cannot hold at rest
        ax.plot(r_c[ok], rel[ok], ls, color="black", lw=1.3, label=_release_label(mu))
    if p["lock"] is not None:
        ax.axvspan(r_c[0], p["lock"], facecolor="0.45", hatch="\\\\", edgecolor="0.3")
    ax.axvspan(*TRICK_RANGE, facecolor="none", edgecolor="#d62728", lw=1.2, ls="-.")
    ax.set(xlim=(d["r_c"][0], d["r_c"][-1]), ylim=(0, T_TOP))
    ax.set_title(label(get_material(p["model"], **p["params"])), fontsize=10)
    b = p["boundary_at_rest"]
    if b is not None:
        ax.text(
            0.98,
            0.96,
            f"at rest $\\mu_c$ falls with $r_c$ below $r_c$ = {b:.2f}",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8.5,
            bbox=dict(facecolor="white", alpha=0.85, edgecolor="none"),
        )


def build_runaway(d):
    """One panel per material, two columns: red where a slip feeds itself
    (``d mu_c/d r_c > 0``: ejection), blue where it does not (re-stick or creep), grey
    where no fold exists (``T_ext > T_max``). A spare panel holds the legend."""
    from matplotlib.patches import Patch

    n = len(d["panels"])
    rows = -(-n // 2)
    fig, axs = figure(rows, 2, size=(10.5, 4.1 * rows), sharex=True, sharey=True)
    used = axs.flat[:n]
    for ax, p in zip(used, d["panels"], strict=True):
        _panel(ax, d, p)
    for k, ax in enumerate(used):
        if k >= n - 2:  # the lowest panel of each column
            ax.set_xlabel(r"$r_c$ (material radius on the coin edge; stretch on top $1/r_c$)")
            ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_ylabel(r"edge tension $T_{ext}/T_0$")
    regions = [
        Patch(color="#fc9272", label=r"$d\mu_c/dr_c > 0$: slip feeds itself (ejection)"),
        Patch(color="#9ecae1", label=r"$d\mu_c/dr_c < 0$: slip starves (re-stick, creep)"),
        Patch(
            facecolor="white",
            hatch="xxx",
            edgecolor="0.3",
            label="Hookean fold not realizable ($R' \\geq 0$)",
        ),
        Patch(
            facecolor="0.45",
            hatch="\\\\",
            edgecolor="0.3",
            label="no such sheet (Gent: beyond locking)",
        ),
        Patch(facecolor="none", edgecolor="#d62728", ls="-.", label="the trick's range of $r_c$"),
    ]
    lines = [ln for ln in used[1].lines if not ln.get_label().startswith("_")]
    if n % 2:  # the spare panel holds the legend
        spare = axs.flat[n]
        spare.set_axis_off()
        spare.legend(handles=regions + lines, loc="center", fontsize=8.5, frameon=False)
    else:
        used[1].legend(handles=regions + lines, loc="upper right", fontsize=7.5, framealpha=0.9)
    fig.suptitle(
        "Where is the release a runaway? The sign of $d\\mu_c/dr_c$ at fixed edge tension",
        fontsize=11,
    )
    caption(
        fig,
        f"extra (paper Sect. 2.1.2, the subcritical claim): r_m = {d['r_m']:g}; a slip starts "
        "on a release line; in the blue region the next event is a re-stick or creep, not "
        "the ejection",
    )
    return fig
