"""``design.png``: how sure the trick is against the stretch, the pull it needs, and which
uncertain input drives the spread of that pull."""

from __future__ import annotations

import numpy as np

from ..output._mpl import caption, figure

SHARE_LABELS = {
    "coin.diameter_mm": "coin diameter",
    "sheet.shear_modulus_MPa": "rubber modulus G",
    "sheet.thickness_mm": "rubber thickness h0",
    "friction.static": r"friction $\mu_s$",
    "friction.kinetic_ratio": r"$\mu_k/\mu_s$",
}
SHARE_COLORS = ("#8c564b", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd")
WINDOW = dict(color="#2ca02c", alpha=0.13, lw=0)
BEYOND = dict(facecolor="#555555", edgecolor="#2b2b2b", alpha=0.35, hatch="\\\\", lw=0)


def _col(rows, key, sub=None):
    out = []
    for r in rows:
        v = r[key] if sub is None else (r[key] or {}).get(sub)
        out.append(np.nan if v is None else v)
    return np.array(out, dtype=float)


def _shade(ax, res, label="recommended window"):
    rec = res.recommended
    if rec is None:
        return
    lo, hi = rec["window"]
    step = np.diff([r["r_c"] for r in res.stretches]).min() / 2 if len(res.stretches) > 1 else 0.01
    ax.axvspan(lo - step, hi + step, **WINDOW, label=label)
    ax.axvline(rec["r_c"], color="#2ca02c", lw=1.4, ls="-")


def _beyond(ax, res, label=None):
    """Dark, hatched, where the model has no answer (``beyond_model``): a softening
    material's limit point, or ``mu_c < 0`` at rest; the notes say which."""
    rows = res.stretches
    step = np.diff([r["r_c"] for r in rows]).min() / 2 if len(rows) > 1 else 0.01
    for r in rows:
        if r.get("beyond_model"):
            ax.axvspan(r["r_c"] - step, r["r_c"] + step, **BEYOND, label=label)
            label = None


def _answered(rows, key):
    """``_col`` with ``nan`` where the model has no answer (not drawn as a probability)."""
    v = _col(rows, key)
    return np.where([bool(r.get("beyond_model")) for r in rows], np.nan, v)


def _probabilities(ax, res, rc):
    rows, d = res.stretches, res.design
    _shade(ax, res)
    _beyond(ax, res, label="beyond the model: no answer (the notes in design.json say why)")
    ok = "P(ok): holds and releases under" + f" {d.max_pull_N:g} N"
    ok += f", above {d.min_pull_N:g} N" if d.min_pull_N else ""
    ax.plot(rc, _answered(rows, "p_ok"), color="black", lw=3.0, label=ok)
    ax.plot(rc, _answered(rows, "p_hold"), color="#1f77b4", lw=1.8, label="P(holds at rest)")
    ax.plot(
        rc,
        _answered(rows, "p_release"),
        color="#ff7f0e",
        lw=1.8,
        ls="--",
        label=f"P(releases under {d.max_pull_N:g} N | holds)",
    )
    ej = _col(rows, "ejects")
    if np.nanmin(ej, initial=1.0) < 0.999:
        ax.plot(rc, ej, color="#9467bd", lw=1.2, ls=":", label="P(first slip ejects | releases)")
    ax.axhline(d.confidence, color="0.4", lw=0.9, ls="--", label=f"confidence {d.confidence:g}")
    ax.set(ylim=(-0.02, 1.02), ylabel="probability")
    ax.legend(fontsize=8, loc="best", framealpha=0.9)
    top = ax.secondary_xaxis(
        "top",
        functions=(lambda x: 2 * x * d.coin_radius_mm, lambda y: y / (2 * d.coin_radius_mm)),
    )
    top.set_xlabel("circle to draw on the relaxed sheet (diameter, mm)")


def _pulls(ax, res, rc):
    rows, d = res.stretches, res.design
    _shade(ax, res)
    _beyond(ax, res)
    p05, p25, p50 = (
        _col(rows, "pull_N", "p05"),
        _col(rows, "pull_N", "p25"),
        _col(rows, "pull_N", "p50"),
    )
    p75, p95 = _col(rows, "pull_N", "p75"), _col(rows, "pull_N", "p95")
    ax.fill_between(rc, p05, p95, color="#1f77b4", alpha=0.2, lw=0, label="5-95 % of samples")
    ax.fill_between(rc, p25, p75, color="#1f77b4", alpha=0.35, lw=0, label="25-75 %")
    ax.plot(rc, p50, color="#1f77b4", lw=1.8, label="median")
    ax.axhline(d.max_pull_N, color="#d62728", lw=1.4, label=f"max_pull_N = {d.max_pull_N:g} N")
    if d.min_pull_N:
        ax.axhline(
            d.min_pull_N, color="#d62728", lw=1.4, ls="--", label=f"min_pull_N = {d.min_pull_N:g} N"
        )
    fin = p95[np.isfinite(p95)]
    if fin.size and np.nanmin(p05) > 0:
        from matplotlib.ticker import FuncFormatter

        ax.set_yscale("log")
        plain = FuncFormatter(lambda v, _: f"{v:.10g}")  # 4, not 4x10^0
        ax.yaxis.set_major_formatter(plain)
        ax.yaxis.set_minor_formatter(FuncFormatter(lambda v, _: _minor_label(v)))
    ax.set_ylabel("pull on the held edge at release (N)")
    ax.legend(fontsize=8, loc="best", framealpha=0.9)


def _minor_label(v: float) -> str:
    """A log axis's minor tick label: 2 and 5 times a power of ten only (no crowding)."""
    m = v / 10.0 ** np.floor(np.log10(v) + 1e-9)
    return f"{v:.10g}" if round(m) in (2, 5) and abs(m - round(m)) < 1e-6 else ""


def _shares(ax, res, rc):
    rows = res.stretches
    _shade(ax, res, label=None)
    _beyond(ax, res)
    keys = [k for k in SHARE_LABELS if np.nanmax(_col(rows, "variance_share", k), initial=0) > 1e-6]
    if not keys:
        ax.text(
            0.5,
            0.5,
            "no uncertain input changes the pull",
            ha="center",
            va="center",
            transform=ax.transAxes,
        )
    else:
        beyond = np.array([bool(r.get("beyond_model")) for r in rows])
        ys = [
            np.where(beyond, np.nan, np.nan_to_num(_col(rows, "variance_share", k))) for k in keys
        ]
        colors = [SHARE_COLORS[list(SHARE_LABELS).index(k)] for k in keys]
        ax.stackplot(rc, ys, labels=[SHARE_LABELS[k] for k in keys], colors=colors, alpha=0.85)
        ax.legend(fontsize=8, loc="upper right", framealpha=0.9)
    ax.set(ylim=(0, 1), ylabel="share of the pull's spread\n(variance of log pull)")
    ax.set_xlabel(r"$r_c$: radius of the circle / coin radius (stretch on the coin $1/r_c$)")


def _cap(text: str) -> str:
    return text[:1].upper() + text[1:]


def build_design_figure(res):
    """The three panels and the caption of a design (see the module's docstring).

    Parameters
    ----------
    res : DesignResult
        The computed design.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axs = figure(3, 1, size=(8.0, 10.5), sharex=True, height_ratios=(1.2, 1.1, 0.8))
    rc = np.array([r["r_c"] for r in res.stretches])
    _probabilities(axs[0, 0], res, rc)
    _pulls(axs[1, 0], res, rc)
    _shares(axs[2, 0], res, rc)
    d = res.design
    axs[0, 0].set_title(
        f"{d.name}\n{d.material.spec()}; {len(d.r_c)} stretches x {d.samples} samples, "
        f"seed {d.seed}",
        fontsize=11,
    )
    for ax in axs.flat:
        ax.grid(alpha=0.3)
        ax.set_xlim(rc.min(), rc.max()) if rc.size > 1 else None
    text = _cap(res.sentence) + ". " + _cap(res.reason) + "."
    if res.notes:
        text += " " + "; ".join(res.notes) + "."
    caption(fig, text.replace(" %", "\u00a0%"))  # never "99.9" and "%" on two lines
    return fig
