"""The timeline of one run: ``T_ext``, ``r_c`` and ``mu_c`` against time, events marked,
and the slip itself (``mu_c`` against ``r_c``) beside them.

:func:`timeline_data` turns a :class:`~ctrt_sim.sim.result.Result` into plain arrays;
:func:`build_timeline` draws them (Agg, no pyplot). Units: s, T0, coin radii.
"""

from __future__ import annotations

import numpy as np

from ..errors import CtrtError
from ..sim.kinds import EventKind, Phase, StopReason
from ._mpl import caption, figure, text_width

NO_POCKET = "coin ejected:\nno pocket"
NUMBER_PT = 7.5  # the event numbers over the push panel


def timeline_data(res) -> dict:
    """A run as arrays: ``dict(name, material, r_c0, mu_s, mu_k, mu_rest, drag, t, T_ext, r_c,
    mu_c, phase, events, push_t, push_T, stop_reason, source)``. ``mu_c`` is ``nan`` after
    ejection; ``mu_rest`` is ``mu_c`` at rest (``T_ext = 0``), None if it cannot be solved."""
    from ..model.equilibrium import rest_friction

    sc, rows = res.scene, res.rows
    try:
        mu_rest = rest_friction(sc.r_c, material=sc.material, r_m=sc.r_m, rtol=sc.rtol)
    except CtrtError:
        mu_rest = None

    def col(k):
        return np.array([np.nan if r[k] is None else r[k] for r in rows], dtype=float)

    bp = sc.push.breakpoints()
    return dict(
        name=sc.name,
        material=repr(sc.material),
        r_c0=sc.r_c,
        mu_s=sc.mu_s,
        mu_k=sc.mu_k,
        mu_rest=mu_rest,
        drag=sc.drag,
        t=col("t_s"),
        T_ext=col("T_ext_T0"),
        r_c=col("r_c"),
        mu_c=col("mu_c"),
        phase=np.array([r["phase"] for r in rows]),
        events=[e.as_dict() for e in res.events],
        push_t=np.array(bp),
        push_T=np.array([sc.push.T_ext(t) for t in bp]),
        stop_reason=res.stop_reason,
        source=sc.path or sc.name,
    )


def _mu_lines(d):
    return dict(
        s=dict(y=d["mu_s"], color="tab:red", ls="--", lw=1.2, label=rf"$\mu_s = {d['mu_s']:g}$"),
        k=dict(y=d["mu_k"], color="tab:orange", ls="-.", lw=1.2, label=rf"$\mu_k = {d['mu_k']:g}$"),
    )


def _series(aT, ar, am, d):
    t = d["t"]
    aT.plot(d["push_t"], d["push_T"], ":", color="0.5", lw=1.2, label="push as scheduled")
    aT.plot(t, d["T_ext"], color="tab:blue", lw=1.8, label="simulated")
    aT.set_ylabel(r"edge tension $T_{ext}/T_0$")
    live = np.isfinite(d["r_c"])
    ar.plot(t[live], d["r_c"][live], color="tab:purple", lw=1.8, label=r"$r_c$")
    ar.set_ylabel(r"$r_c$ (on the edge)")
    fin = np.isfinite(d["mu_c"])
    am.plot(t[fin], d["mu_c"][fin], color="tab:green", lw=1.8, label=r"$\mu_c$ (required)")
    for kw in _mu_lines(d).values():
        am.axhline(**kw)
    top = 2.2 * d["mu_s"]
    bottom = 0.0
    if fin.any():  # the first state (at rest, or where the push starts) is always in view
        top = max(top, 1.15 * float(d["mu_c"][fin][0]))
        low = float(np.min(d["mu_c"][fin]))
        if low < 0:  # friction needed the other way round the edge: in view below 0
            bottom = low - 0.08 * (top - low)
    am.set(ylim=(bottom, top), ylabel=r"$\mu_c$ (needed)", xlabel=r"$t$ (s)")


def no_pocket(d) -> bool:
    """The pocket cannot hold even at rest (``mu_c(T_ext = 0) > mu_s``): no pocket forms."""
    return d.get("mu_rest") is not None and d["mu_rest"] > d["mu_s"] * (1 + 1e-9)


MAX_EVENTS_LISTED = 14


def number_groups(d, t_end, width_pt):
    """The event numbers over the push panel: events closer than a number's width share
    one label (``"4-6"``), and labels that would touch go to the next of three rows.

    Parameters
    ----------
    d : dict
        From :func:`timeline_data`.
    t_end : float
        The time axis' end (s).
    width_pt : float
        The push panel's width (points).

    Returns
    -------
    list of tuple
        ``(text, t, row, colour)`` per label.
    """
    n = len(d["events"])
    shown = [
        (i, ev) for i, ev in enumerate(d["events"], start=1) if i <= MAX_EVENTS_LISTED or i > n - 3
    ]
    near = 0.6 * text_width("0", NUMBER_PT) / max(width_pt, 1.0) * t_end
    clusters: list[list] = []
    for i, ev in shown:
        if clusters and ev["t"] - clusters[-1][-1][1]["t"] < near and clusters[-1][-1][0] == i - 1:
            clusters[-1].append((i, ev))
        else:
            clusters.append([(i, ev)])
    out, ends = [], [-np.inf] * 3  # where each row's last label ends (in t)
    for c in clusters:
        a, b = c[0][0], c[-1][0]
        text = str(a) if a == b else f"{a}\u2013{b}"
        t = 0.5 * (c[0][1]["t"] + c[-1][1]["t"])
        half = 0.5 * (text_width(text, NUMBER_PT) + 3) / max(width_pt, 1.0) * t_end
        row = next((k for k in range(3) if ends[k] < t - half), int(np.argmin(ends)))
        ends[row] = t + half
        out.append((text, t, row, EventKind(c[-1][1]["kind"]).color))
    return out


def _events(aT, ar, am, d, t_end):
    """Each event a vertical line, numbered at the top of the push panel."""
    for ev in d["events"]:
        c = EventKind(ev["kind"]).color
        for ax in (aT, ar, am):
            ax.axvline(ev["t"], color=c, lw=0.9, ls="--", alpha=0.8)
    width_pt = aT.get_position().width * aT.figure.get_figwidth() * 72
    for text, t, row, c in number_groups(d, t_end, width_pt):
        aT.annotate(
            text,
            (t, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(0, 2 + 9 * row),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=NUMBER_PT,
            color=c,
            weight="bold",
            gid="event-number",
        )
    ej = [ev for ev in d["events"] if ev["kind"] == EventKind.EJECTION]
    for ax in (aT, ar, am):
        if ej:
            ax.axvspan(ej[0]["t"], t_end, color="0.85", alpha=0.5, lw=0)
        ax.grid(alpha=0.3)
        ax.set_xlim(0, t_end)
        ax.legend(fontsize=7.5, loc="upper left")
    if ej:
        ar.text(
            0.5 * (ej[0]["t"] + t_end),
            0.06,
            "no pocket formed:\nthe rubber slid off" if no_pocket(d) else NO_POCKET,
            transform=ar.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=8,
            color="0.35",
        )


def _event_list(ax, d):
    """The events as a numbered list (the first and last ones when there are many)."""
    ax.axis("off")
    ev = list(enumerate(d["events"], start=1))
    if len(ev) > MAX_EVENTS_LISTED:
        ev = ev[: MAX_EVENTS_LISTED - 3] + [None] + ev[-3:]
    lines = (
        ["  #      t (s)  event            T_ext/T0     r_c"]
        if ev
        else ["no events: the pocket held"]
    )
    for item in ev:
        if item is None:
            lines.append(f"   ... {len(d['events']) - MAX_EVENTS_LISTED + 1} more ...")
            continue
        i, e = item
        lines.append(
            f"{i:>3}  {e['t']:9.4f}  {EventKind(e['kind']).words:<13}"
            f"  {e['T_ext']:.4f}  {e['r_c']:.4f}"
        )
    lines.append(f"outcome: {outcome_words(d)}")
    ax.text(
        0.0,
        1.0,
        "\n".join(lines),
        transform=ax.transAxes,
        va="top",
        ha="left",
        fontsize=8,
        family="monospace",
    )


def outcome_words(d) -> str:
    """How the run ended, in words; a pocket that cannot hold at rest says so."""
    if no_pocket(d):
        return (
            f"no pocket formed: the rubber slid off\n"
            f"         at once (mu_c at rest {d['mu_rest']:.4g} > mu_s {d['mu_s']:g})"
        )
    return StopReason(d["stop_reason"]).words


def slip_top(d, moving) -> float:
    """The top of the slip panel's mu_c axis: it holds every sliding state up to 97 % of
    the way along ``r_c`` (mu_c grows without bound as the fold vanishes at the end),
    and the friction lines.

    Parameters
    ----------
    d : dict
        From :func:`timeline_data`.
    moving : ndarray of bool
        The rows where the rubber slides (slip or creep) with a finite ``mu_c``.

    Returns
    -------
    float
    """
    r, mu = d["r_c"][moving], d["mu_c"][moving]
    lo, hi = float(r.min()), float(r.max())
    body = mu[r <= lo + 0.97 * (hi - lo)] if hi > lo else mu
    return max(1.08 * float(body.max()), 1.25 * d["mu_s"])


def _slip_title(d, fin) -> str:
    """What slid, and at which edge tension."""
    parts = []
    creep = (d["phase"] == Phase.CREEP) & fin
    if creep.any():
        a, b = float(d["T_ext"][creep].min()), float(d["T_ext"][creep].max())
        parts.append(f"creep while $T_{{ext}}$ rose from {a:.4f} to {b:.4f} $T_0$")
    slip = (d["phase"] == Phase.SLIP) & fin
    if slip.any() and d.get("drag") is None:
        Ts = sorted({round(float(x), 4) for x in d["T_ext"][slip]})
        at = ", ".join(f"{x:.4f}" for x in Ts[:3]) + (", ..." if len(Ts) > 3 else "")
        parts.append(f"slip at frozen $T_{{ext}}$ = {at} $T_0$")
    elif slip.any():
        a, b = float(d["T_ext"][slip].min()), float(d["T_ext"][slip].max())
        parts.append(f"rate-dependent slip over $T_{{ext}}$ = {a:.4f} to {b:.4f} $T_0$")
    return "the rubber sliding over the coin's edge" + "".join(f"\n{p}" for p in parts)


def _slip_panel(ac, d):
    """The slip and creep themselves: ``mu_c`` against ``r_c`` while the rubber slides."""
    fin = np.isfinite(d["mu_c"])
    moving = ((d["phase"] == Phase.SLIP) | (d["phase"] == Phase.CREEP)) & fin
    if not moving.any():
        ac.axis("off")
        ac.text(0.5, 0.5, "no slip in this push", ha="center", transform=ac.transAxes)
        return
    top = slip_top(d, moving)
    shown = fin & (d["mu_c"] <= 0.985 * top)  # mu_c grows without bound as the fold vanishes
    for phase, mk in ((Phase.CREEP, "o"), (Phase.SLIP, ".")):
        sel = shown & (d["phase"] == phase)
        if sel.any():
            label = rf"$\mu_c$ while {phase.words}"
            ac.plot(
                d["r_c"][sel], d["mu_c"][sel], mk, color=phase.color, ms=4, zorder=3, label=label
            )
    for kw in _mu_lines(d).values():
        ac.axhline(**kw)
    ej = [ev for ev in d["events"] if ev["kind"] == EventKind.EJECTION]
    if ej:
        ac.axvline(
            ej[0]["r_c"],
            color="black",
            lw=1.0,
            ls=(0, (4, 2)),
            label=r"ejection: $T_{ext} = T_{max}(r_c)$",
        )
    ac.set_title(_slip_title(d, fin), fontsize=9.5)
    ac.set(xlabel=r"$r_c$ (material radius at coin edge)", ylabel=r"$\mu_c$", ylim=(0, top))
    ac.legend(fontsize=7.5, loc="upper left")
    ac.grid(alpha=0.3)


def build_timeline(d, note: str | None = None):
    """The timeline figure of :func:`timeline_data`; ``note`` is the caption.

    Parameters
    ----------
    d : dict
        From :func:`timeline_data`.
    note : str, optional
        The caption (default: the scene file and what the numbers mark).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from pathlib import Path

    fig = figure(size=(12, 7.6))[0]
    fig.clear()
    axd = fig.subplot_mosaic([["T", "casc"], ["rc", "casc"], ["mu", "list"]], width_ratios=(1.9, 1))
    aT, ar, am = axd["T"], axd["rc"], axd["mu"]
    ar.sharex(aT)
    am.sharex(aT)
    for ax in (aT, ar):
        ax.tick_params(labelbottom=False)
    t_end = max(float(d["push_t"][-1]), float(np.nanmax(d["t"], initial=0.0)))
    _series(aT, ar, am, d)
    _events(aT, ar, am, d, t_end)
    _slip_panel(axd["casc"], d)
    _event_list(axd["list"], d)
    fig.align_ylabels([aT, ar, am])
    fig.suptitle(
        f"Simulated push: {d['name']}\n{d['material']}, $r_c$ = {d['r_c0']:g} at rest, "
        f"$\\mu_s$ = {d['mu_s']:g}, $\\mu_k$ = {d['mu_k']:g}",
        fontsize=11,
    )
    caption(fig, note or f"simulated push of {Path(d['source']).name}; numbers mark events")
    return fig
