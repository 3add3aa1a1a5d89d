"""The sweep plot: release tension and event times against each swept parameter."""

from __future__ import annotations

import math
from pathlib import Path

from ..model import capstan
from .spec import STEP_RE, Sweep, cell

_LABELS = {
    "sheet.r_c": "$r_c$: material radius on the coin's edge (coin radii)",
    "sheet.r_m": "$r_m$: material radius of the held edge (coin radii)",
    "friction.static": "static friction $\\mu_s$",
    "friction.kinetic": "kinetic friction $\\mu_k$",
    "slip.drag": "slip drag $\\eta$ ($T_0$ s per unit $r_c$)",
    "push.speed": "push speed (x the base scene's)",
    "push.dt": "output step dt (s)",
    "push.start": "initial edge tension ($T_0$)",
    "material.J_m": "Gent $J_m$",
    "material.C01_over_C10": "Mooney-Rivlin $C_{01}/C_{10}$",
    "material.model": "material",
    "solver.rtol": "solver rtol",
}
_SHORT = {
    "sheet.r_c": "$r_c$",
    "sheet.r_m": "$r_m$",
    "friction.static": "$\\mu_s$",
    "friction.kinetic": "$\\mu_k$",
    "slip.drag": "$\\eta$",
    "push.speed": "speed",
    "material.model": "",
}


def _short(key: str, v: str) -> str:
    name = _SHORT.get(key, key if key.startswith("push.steps") else key.split(".")[-1])
    x = _num(v)
    if math.isfinite(x):
        v = f"{x:.4g}"
    return f"{name} = {v}" if name else v


_OUTCOMES = (  # (name, marker, face, edge)
    ("coin ejected", "o", "#d62728", "#d62728"),
    ("slipped, re-stuck (arrested)", "s", "#ff7f0e", "#ff7f0e"),
    ("held: push below the release tension", "o", "white", "#2ca02c"),
    ("invalid or failed", "X", "black", "black"),
)


def _outcome(r) -> int:
    if r["status"] != "ok":
        return 3
    if r["ejected"] == "True":
        return 0
    return 1 if r["released"] == "True" else 2


def _label(key: str) -> str:
    if key in _LABELS:
        return _LABELS[key]
    m = STEP_RE.match(key)
    if m:
        unit = {"ramp_to": "T0", "duration": "s", "hold": "s"}[m.group(2)]
        return f"push step {m.group(1)}: {m.group(2)} ({unit})"
    if key.startswith("units."):
        return key[6:].replace("_mm", " (mm)").replace("_MPa", " (MPa)")
    return key


def _num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def _position(x, cats):
    if cats is None:
        return lambda r: _num(r[x])
    return lambda r: cats.index(r[x])


def _log_axis(ax, which, vals):
    """A log axis ticked at the swept values themselves."""
    from matplotlib.ticker import FixedLocator, NullLocator

    getattr(ax, f"set_{which}scale")("log")
    axis = ax.xaxis if which == "x" else ax.yaxis
    axis.set_major_locator(FixedLocator(list(vals)))
    axis.set_minor_locator(NullLocator())
    getattr(ax, f"set_{which}ticks")(list(vals), [f"{v:.3g}" for v in vals])


def _outcome_panel(ax, sweep, rows, xy):
    seen = set()
    for r in rows:
        k = _outcome(r)
        name, m, fc, ec = _OUTCOMES[k]
        ax.plot(
            _num(r[xy[0]]),
            _num(r[xy[1]]),
            m,
            mfc=fc,
            mec=ec,
            ms=11,
            mew=1.5,
            ls="",
            label=None if k in seen else name,
        )
        seen.add(k)
        dt = _num(r["ejection_t_s"]) - _num(r["release_t_s"])
        if k == 0 and dt > 0:
            ax.annotate(
                f"{dt:.3g} s",
                (_num(r[xy[0]]), _num(r[xy[1]])),
                textcoords="offset points",
                xytext=(0, 8),
                ha="center",
                fontsize=7,
            )
    for which, key in (("x", xy[0]), ("y", xy[1])):
        getattr(ax, f"set_{which}label")(_label(key))
        if key in sweep.log_keys:
            _log_axis(ax, which, sweep.values[sweep.keys.index(key)])
    ax.margins(0.12)
    ax.grid(alpha=0.3)
    ax.set_title(
        "outcome of each push\n(label: time from slip onset to ejection; none: instantaneous)",
        fontsize=9,
    )
    ax.legend(fontsize=8, loc="best")


def _draw_group(ax_T, ax_t, pos, rs, color, lab, many):
    """One combination of the other parameters: release tension (top), event times (bottom)."""
    ok = [r for r in sorted(rs, key=pos) if r["status"] == "ok"]
    lw = 0.8 if many else 1.4
    ax_T.plot(
        [pos(r) for r in ok],
        [_num(r["release_tension_T0"]) for r in ok],
        "-",
        color=color,
        lw=lw,
        label=lab,
    )
    for r in ok:
        filled = r["ejected"] == "True"
        held_after_slip = r["released"] == "True" and not filled
        ax_T.plot(
            pos(r),
            _num(r["release_tension_T0"]),
            "o" if filled or not held_after_slip else "s",
            mfc=color if filled else "white",
            mec=color,
            ms=6,
        )
    ej = [r for r in ok if r["ejected"] == "True"]
    ax_t.plot(
        [pos(r) for r in ej], [_num(r["ejection_t_s"]) for r in ej], "o-", color=color, lw=lw, ms=5
    )
    rel = [r for r in ok if r["released"] == "True"]
    ax_t.plot(
        [pos(r) for r in rel],
        [_num(r["release_t_s"]) for r in rel],
        "x--",
        color=color,
        lw=0.6,
        ms=5,
    )


def _column(axs, j, sweep, rows, x, varied, numeric, T0):
    """The two panels of parameter ``x``: one line per combination of the others."""
    import matplotlib.pyplot as plt

    keys = list(sweep.keys)
    others = [k for k in varied if k != x]
    groups: dict[tuple, list] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    cat = x not in numeric
    cats = [cell(v) for v in sweep.values[keys.index(x)]]
    many = len(groups) > 10
    pos = _position(x, cats if cat else None)
    for g, (gk, rs) in enumerate(sorted(groups.items())):
        lab = (
            None
            if many or not others
            else ", ".join(_short(k, v) for k, v in zip(others, gk, strict=True))
        )
        color = "0.55" if many else plt.get_cmap("tab10")(g % 10)
        _draw_group(axs[0][j], axs[1][j], pos, rs, color, lab, many)
    peak = [_num(r["push_peak_T0"]) for r in rows if r["status"] == "ok"]
    flat_peak = bool(peak) and max(peak) == min(peak)
    if flat_peak:
        axs[0][j].axhline(peak[0], color="k", ls=":", lw=1, label="push peak")
    axs[0][j].set_ylabel("release tension $T_{ext}/T_0$   ($T_0 = 4 G h_0$)")
    axs[1][j].set_ylabel("time (s):  x slip starts,  o coin ejected")
    for i in (0, 1):
        axs[i][j].set_xlabel(_label(x))
        axs[i][j].grid(alpha=0.3)
        if x in sweep.log_keys:
            _log_axis(axs[i][j], "x", sweep.values[keys.index(x)])
        if cat:
            axs[i][j].set_xticks(range(len(cats)), cats)
    if T0 is not None:
        sec = axs[0][j].secondary_yaxis("right", functions=(lambda t: t * T0, lambda s: s / T0))
        sec.set_ylabel("N/m")
    if (others and not many) or flat_peak:
        axs[0][j].legend(fontsize=7.5, loc="best")


def plot_sweep(sweep: Sweep, rows: list[dict], path: Path) -> None:
    """Release tension and event times against each swept numeric parameter, one line
    per combination of the other parameters, written to ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    keys = list(sweep.keys)
    varied = [k for k, v in zip(keys, sweep.values, strict=True) if len(v) > 1]
    numeric = [
        k for k in varied if all(not isinstance(x, str) for x in sweep.values[keys.index(k)])
    ]
    xs = numeric[:4] or varied[:1] or keys[:1]
    ncol = len(xs)
    plane = len(varied) == 2 and len(numeric) == 2  # an outcome panel over the two keys
    fig = plt.figure(figsize=(5.2 * (ncol + plane) + 0.8, 7.4), layout="constrained")
    gs = fig.add_gridspec(2, ncol + plane)
    axs = [[fig.add_subplot(gs[i, j]) for j in range(ncol)] for i in (0, 1)]
    if plane:
        _outcome_panel(fig.add_subplot(gs[:, ncol]), sweep, rows, numeric)
    units = sweep.units or (sweep.base or {}).get("units")
    T0 = None
    if isinstance(units, dict) and "shear_modulus_MPa" in units and "thickness_mm" in units:
        T0 = capstan.T0_N_per_m(units["shear_modulus_MPa"], units["thickness_mm"])
    for j, x in enumerate(xs):
        _column(axs, j, sweep, rows, x, varied, numeric, T0)
    n_bad = sum(1 for r in rows if r["status"] != "ok")
    fixed = [_short(k, cell(v[0])) for k, v in zip(keys, sweep.values, strict=True) if len(v) == 1]
    fig.suptitle(
        f"{sweep.name}: {len(rows)} points"
        + (f" ({n_bad} invalid or failed, not drawn)" if n_bad else "")
        + (f"; fixed {', '.join(fixed)}" if fixed else "")
        + "\ntop: filled o coin ejected, open o the push never reached the release tension,"
        " open square slipped but re-stuck (arrested)",
        fontsize=10,
    )
    fig.savefig(path, dpi=110)
    plt.close(fig)
