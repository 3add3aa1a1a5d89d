"""The sweep plot: release tension, event times and outcomes against the swept parameters.

Only panels that carry information are drawn: a quantity that is the same at every
point, or event times that follow from the release tension alone (a steady ramp
whose cascade ejects at once: ``t = T_release / rate``), are stated in the header
instead. Curves of different groups that coincide stay visible: the earlier group is
drawn wider and with larger markers, under the later ones.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from ..model import capstan
from ..output._mpl import blank, text_width, wrap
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
_OUTCOMES = (  # (name, marker, face, edge)
    ("coin ejected", "o", "#d62728", "#d62728"),
    ("slipped, re-stuck (arrested)", "s", "#ff7f0e", "#ff7f0e"),
    ("held: push below the release tension", "o", "white", "#2ca02c"),
    ("invalid or failed", "X", "black", "black"),
)
_MARKER_NAMES = {
    0: "release tension: the coin was ejected",
    2: "release tension: the push never reached it",
    1: "release tension: slipped, re-stuck (arrested)",
}
_T_LABEL = "release tension $T_{ext}/T_0$   ($T_0 = 4 G h_0$)"
_TITLE_PT = 10.0
REL = 1e-9  # values equal to this relative precision count as the same


def digits(vals) -> int:
    """The fewest significant digits (3 to 8) that tell the swept values apart: the
    axis ticks and the legends print each value the same way."""
    nums = [float(v) for v in vals if not isinstance(v, str)]
    for n in range(3, 9):
        if len({f"{v:.{n}g}" for v in nums}) == len(set(nums)):
            return n
    return 8


def _short(key: str, v: str, n: int = 3) -> str:
    name = _SHORT.get(key, key if key.startswith("push.steps") else key.split(".")[-1])
    x = _num(v)
    if math.isfinite(x):
        v = f"{x:.{n}g}"
    return f"{name} = {v}" if name else v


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
    if key.startswith("material."):
        return _parameter_label(key.partition(".")[2])
    return key


def _parameter_label(name: str) -> str:
    """A material parameter as its models declare it: ``Gent $J_m$``."""
    from ..model.catalog import MATERIALS

    owners = {cls: {p.name: p for p in cls.parameters}.get(name) for cls in MATERIALS.values()}
    owners = {cls: p for cls, p in owners.items() if p is not None}
    if not owners:
        return name
    titles = " / ".join(cls.title or cls.name for cls in owners)
    return f"{titles} {next(iter(owners.values())).tex}"


def _num(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return math.nan
    return v


def _same(vals) -> bool:
    """All (finite) values equal to :data:`REL`; True for none."""
    v = np.asarray([x for x in vals if math.isfinite(x)], float)
    return v.size == 0 or bool(np.ptp(v) <= REL * max(1.0, float(np.max(np.abs(v)))))


# ------------------------------------------------------------------ what is worth drawing


def _col(rows, key):
    return [_num(r[key]) for r in rows]


def _times_follow_tension(ok) -> tuple[bool, str]:
    """Whether every event time follows from the release tension alone: the slip
    starts at ``t = t0 + T_release / rate`` (one rate for all points) and the coin is
    ejected at that same instant. Returns ``(True, how)`` or ``(False, "")``."""
    rel = [r for r in ok if r["released"] == "True"]
    t, T = np.array(_col(rel, "release_t_s")), np.array(_col(rel, "release_T_ext_T0"))
    if len(rel) < 3 or _same(T) or not (np.isfinite(t).all() and np.isfinite(T).all()):
        return False, ""
    ej = [r for r in ok if r["ejected"] == "True"]
    if any(abs(_num(r["ejection_t_s"]) - _num(r["release_t_s"])) > 1e-9 for r in ej):
        return False, ""
    a, b = np.polyfit(T, t, 1)
    if np.max(np.abs(a * T + b - t)) > 1e-7 * max(1.0, float(np.max(np.abs(t)))) or a <= 0:
        return False, ""
    start = f"{b:.4g} s + " if abs(b) > 1e-9 else ""
    eject = ", the coin ejected at that instant" if ej else ""
    return True, f"every slip starts at t = {start}$T_{{release}}$ / ({1 / a:.4g} $T_0$/s){eject}"


def _facts(sweep: Sweep, rows: list[dict]) -> dict:
    """Which panel rows carry information, and the header notes for those that do not."""
    ok = [r for r in rows if r["status"] == "ok"]
    T = _col(ok, "release_tension_T0")
    notes, kinds = [], []
    if ok and not _same(T):
        kinds.append("tension")
    elif any(math.isfinite(x) for x in T):
        notes.append(
            f"release tension {next(x for x in T if math.isfinite(x)):.4g} $T_0$ at every point"
        )
    times = [x for k in ("release_t_s", "ejection_t_s") for x in _col(ok, k)]
    follow, how = _times_follow_tension(ok) if kinds else (False, "")
    if follow:
        notes.append(how)
    elif not _same(times):
        kinds.append("time")
    elif any(math.isfinite(x) for x in times):
        notes.append(f"every event at t = {next(x for x in times if math.isfinite(x)):.4g} s")
    else:
        notes.append("no point slipped")
    peak = [x for x in _col(ok, "push_peak_T0") if math.isfinite(x)]
    flat_peak = bool(peak) and _same(peak)
    peak_line = flat_peak and any(x > peak[0] for x in T if math.isfinite(x))
    if flat_peak and not peak_line:
        notes.append(f"push peak {peak[0]:.4g} $T_0$, above every release tension")
    outcomes = {_outcome(r) for r in rows}
    delays = any(_delay(r) > 0 for r in ok)
    if len(outcomes) == 1 and not delays and rows:
        notes.append(f"every point: {_OUTCOMES[outcomes.pop()][0]}")
        outcome_panel = False
    else:
        outcome_panel = True
    return dict(kinds=kinds or ["tension"], notes=notes, peak_line=peak_line, outcome=outcome_panel)


def _delay(r) -> float:
    d = _num(r["ejection_t_s"]) - _num(r["release_t_s"])
    return d if r["ejected"] == "True" and math.isfinite(d) else 0.0


# ------------------------------------------------------------------------- drawing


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
    n = digits(vals)
    getattr(ax, f"set_{which}ticks")(list(vals), [f"{v:.{n}g}" for v in vals])


def _outcome_panel(ax, sweep, rows, xy):
    seen = set()
    for r in rows:
        k = _outcome(r)
        name, m, fc, ec = _OUTCOMES[k]
        x, y = _num(r[xy[0]]), _num(r[xy[1]])
        ax.plot(x, y, m, mfc=fc, mec=ec, ms=11, mew=1.5, ls="", label=None if k in seen else name)
        seen.add(k)
        if _delay(r) > 0:
            ax.annotate(
                f"{_delay(r):.3g} s",
                (x, y),
                textcoords="offset points",
                xytext=(0, 9),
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


def _style(g, n, many, nest):
    """Line width and marker size of group ``g`` of ``n``. Where groups coincide
    (``nest``), earlier groups are drawn wider and larger, under the later ones, so that
    they show as stacked lines and nested markers."""
    if many:
        return 0.8, 5.0
    if not nest:
        return 1.5, 6.0
    k = n - 1 - g
    return min(1.1 + 0.9 * k, 4.0), min(4.5 + 2.4 * k, 12.0)


_Y = {"tension": ("release_tension_T0",), "time": ("release_t_s", "ejection_t_s")}
_NEVER = "never ejected: "


def _coincide(groups, pos, kind) -> bool:
    """Whether two groups put a point at the same place in a panel of ``kind`` (within
    1 % of the panel's range)."""
    keys = _Y[kind][-1:]  # the times: only the ejections are drawn per group (release: thin)
    pts = {
        g: {(pos(r), _num(r[k])) for r in rs if r["status"] == "ok" for k in keys}
        for g, rs in groups.items()
    }
    ys = [y for p in pts.values() for _, y in p if math.isfinite(y)]
    if not ys:
        return False
    tol = 0.01 * (max(ys) - min(ys)) + REL * max(1.0, max(abs(y) for y in ys))
    for a, b in itertools.combinations(pts.values(), 2):
        for xa, ya in a:
            if any(xa == xb and abs(ya - yb) <= tol for xb, yb in b):
                return True
    return False


def _draw_tension(ax, pos, ok, color, lab, lw, ms, z):
    ax.plot(
        [pos(r) for r in ok],
        _col(ok, "release_tension_T0"),
        "-",
        color=color,
        lw=lw,
        label=lab,
        zorder=z,
    )
    for r in ok:
        filled = r["ejected"] == "True"
        arrested = r["released"] == "True" and not filled
        ax.plot(
            pos(r),
            _num(r["release_tension_T0"]),
            "s" if arrested else "o",
            mfc=color if filled else "white",
            mec=color,
            ms=ms,
            mew=1.4,
            zorder=z,
        )


def _draw_time(ax, pos, ok, color, lab, lw, ms, z):
    ej = [r for r in ok if r["ejected"] == "True"]
    ax.plot(
        [pos(r) for r in ej],
        _col(ej, "ejection_t_s"),
        "o-",
        color=color,
        lw=lw,
        ms=ms,
        label=lab,
        zorder=z,
    )
    rel = [r for r in ok if r["released"] == "True"]
    ax.plot([pos(r) for r in rel], _col(rel, "release_t_s"), "--", color=color, lw=0.8, zorder=z)
    ax.plot(
        [pos(r) for r in rel],
        _col(rel, "release_t_s"),
        "x",
        color="black",
        ms=5.5,
        mew=1.3,
        ls="",
        zorder=10,
    )


def _column(axs, kinds, sweep, rows, x, varied, numeric, facts):
    """The panels of parameter ``x`` (one per kind): one line per combination of the others."""
    from matplotlib import colormaps

    keys = list(sweep.keys)
    others = [k for k in varied if k != x]
    groups: dict[tuple, list] = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    cats = None if x in numeric else [cell(v) for v in sweep.values[keys.index(x)]]
    many = len(groups) > 10
    pos = _position(x, cats)
    nest = {kind: _coincide(groups, pos, kind) for kind in kinds}
    n_dig, never = [digits(sweep.values[keys.index(k)]) for k in others], {}
    for g, (gk, rs) in enumerate(sorted(groups.items())):
        lab = None if many or not others else ", ".join(map(_short, others, gk, n_dig))
        color = "0.55" if many else colormaps["tab10"](g % 10)
        ok = [r for r in sorted(rs, key=pos) if r["status"] == "ok"]
        for ax, kind in zip(axs, kinds, strict=True):
            lw, ms = _style(g, len(groups), many, nest[kind])
            draw = _draw_tension if kind == "tension" else _draw_time
            ejects = kind == "tension" or any(r["ejected"] == "True" for r in ok)
            if lab and not ejects:  # no line to name: the legend's title lists the group
                never.setdefault(kind, []).append(lab)
            draw(ax, pos, ok, color, lab if ejects else None, lw, ms, 2 + g)
    for ax, kind in zip(axs, kinds, strict=True):
        ax.set_xlabel(_label(x))
        ax.set_ylabel(_T_LABEL if kind == "tension" else "time (s)")
        ax.grid(alpha=0.3)
        if x in sweep.log_keys:
            _log_axis(ax, "x", sweep.values[keys.index(x)])
        if cats:
            ax.set_xticks(range(len(cats)), cats)
        if kind == "tension" and facts["peak_line"]:
            peak = next(_num(r["push_peak_T0"]) for r in rows if r["status"] == "ok")
            ax.axhline(peak, color="k", ls=":", lw=1, label="push peak")
        if (others and not many) or (kind == "tension" and facts["peak_line"]):
            title = _NEVER + "; ".join(never[kind]) if never.get(kind) else None
            h, labels = ax.get_legend_handles_labels()
            ax.legend(h, labels, fontsize=7.5, loc="best", title=title, title_fontsize=7.5)


def _marker_legend(fig, kinds, rows):
    """The markers' meanings, only those that appear in the figure."""
    from matplotlib.lines import Line2D

    ok = [r for r in rows if r["status"] == "ok"]
    seen = {_outcome(r) for r in ok}
    h = []
    if "tension" in kinds:
        for k, kw in (
            (0, dict(color="0.3")),
            (2, dict(mfc="white", mec="0.3")),
            (1, dict(mfc="white", mec="0.3", marker="s")),
        ):
            if k in seen:
                kw = dict(dict(marker="o", ls=""), **kw)
                h.append(Line2D([], [], label=_MARKER_NAMES[k], **kw))
    if "time" in kinds:
        if any(r["released"] == "True" for r in ok):
            h.append(
                Line2D([], [], marker="x", ls="--", color="black", lw=0.8, label="slip starts")
            )
        if 0 in seen:
            h.append(Line2D([], [], marker="o", ls="-", color="0.3", label="coin ejected"))
    if not h:
        return
    room = 0.95 * fig.get_figwidth() * 72
    widths = [text_width(x.get_label(), 8) + 40 for x in h]
    ncol = len(h) if sum(widths) <= room else max(1, int(room // max(widths)))
    fig.legend(handles=h, loc="outside lower center", ncol=ncol, fontsize=8, frameon=False)


def _header(fig, sweep, rows, facts):
    """The title: what was swept, and the facts the panels do not show, each note kept on
    one line where it fits."""
    keys = list(sweep.keys)
    n_bad = sum(1 for r in rows if r["status"] != "ok")
    fixed = [_short(k, cell(v[0])) for k, v in zip(keys, sweep.values, strict=True) if len(v) == 1]
    head = (
        f"{sweep.name}: {len(rows)} points"
        + (f" ({n_bad} invalid or failed, not drawn)" if n_bad else "")
        + (f"; fixed {', '.join(fixed)}" if fixed else "")
    )
    room = 0.97 * fig.get_figwidth() * 72
    lines = [wrap(fig, head, _TITLE_PT)]
    line = ""
    for note in facts["notes"]:
        trial = f"{line}; {note}" if line else note
        if line and text_width(trial, _TITLE_PT) > room:
            lines.append(wrap(fig, line, _TITLE_PT))
            line = note
        else:
            line = trial
    if line:
        lines.append(wrap(fig, line, _TITLE_PT))
    return "\n".join(lines)


def _T0(sweep):
    units = sweep.units or (sweep.base or {}).get("units")
    if isinstance(units, dict) and "shear_modulus_MPa" in units and "thickness_mm" in units:
        return capstan.T0_N_per_m(units["shear_modulus_MPa"], units["thickness_mm"])
    return None


def _newton_axis(ax, T0):
    sec = ax.secondary_yaxis("right", functions=(lambda t: t * T0, lambda s: s / T0))
    sec.set_ylabel("N/m")


def sweep_figure(sweep: Sweep, rows: list[dict]):
    """The figure of :func:`plot_sweep`.

    Parameters
    ----------
    sweep : Sweep
        The sweep (its keys, values and units).
    rows : list of dict
        One CSV row per point (strings, as in ``sweep.csv``).

    Returns
    -------
    matplotlib.figure.Figure
    """
    keys = list(sweep.keys)
    varied = [k for k, v in zip(keys, sweep.values, strict=True) if len(v) > 1]
    numeric = [
        k for k in varied if all(not isinstance(x, str) for x in sweep.values[keys.index(k)])
    ]
    xs = numeric[:4] or varied[:1] or keys[:1]
    facts = _facts(sweep, rows)
    kinds = facts["kinds"]
    plane = len(varied) == 2 and len(numeric) == 2 and facts["outcome"]
    ncol, nrow = len(xs), len(kinds)
    fig = blank((5.2 * (ncol + plane) + 0.8, 3.6 * nrow + (2.0 if plane and nrow == 1 else 1.4)))
    gs = fig.add_gridspec(nrow, ncol + plane)
    T0 = _T0(sweep)
    for j, x in enumerate(xs):
        axs = [fig.add_subplot(gs[i, j]) for i in range(nrow)]
        _column(axs, kinds, sweep, rows, x, varied, numeric, facts)
        if T0 is not None and kinds[0] == "tension":
            _newton_axis(axs[0], T0)
    if plane:
        _outcome_panel(fig.add_subplot(gs[:, ncol]), sweep, rows, numeric)
    _marker_legend(fig, kinds, rows)
    fig.suptitle(_header(fig, sweep, rows, facts), fontsize=_TITLE_PT)
    return fig


def plot_sweep(sweep: Sweep, rows: list[dict], path: Path) -> None:
    """Release tension, event times and outcomes against each swept numeric parameter,
    one line per combination of the other parameters, written to ``path``.

    Parameters
    ----------
    sweep : Sweep
        The sweep.
    rows : list of dict
        One CSV row per point.
    path : Path
        The ``.png`` to write (the caller writes it atomically).

    Returns
    -------
    None
    """
    fig = sweep_figure(sweep, rows)
    fig.savefig(path, dpi=110)
