"""Plots of the benchmark tables (matplotlib is imported only here).

Every plot keeps its legend out of the data (one legend for the figure, under the
panels) and leaves room inside each panel for the tolerance labels, so no label
covers a curve and no tick label is clipped.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..output.writers import save_figure

LEGEND_FONT = 8
LABEL_FONT = 6
MARGINS = (0.12, 0.1)  # room inside a log-log panel (fraction of the data span)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _legend_below_and_save(fig, axes, path: Path, ncol: int = 3, top: float = 0.93) -> None:
    """One legend for all panels under them, the panels laid out above it (and below
    ``top``, the suptitle's room), written atomically; the figure is freed."""
    plt = _pyplot()
    handles, labels = {}, []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    if labels:
        leg = fig.legend(
            [handles[lab] for lab in labels],
            labels,
            loc="lower center",
            ncol=min(ncol, len(labels)),
            fontsize=LEGEND_FONT,
            frameon=False,
        )
        fig.canvas.draw()
        height = leg.get_window_extent().height / fig.bbox.height
        fig.tight_layout(rect=(0.0, height + 0.01, 1.0, top))
    else:
        fig.tight_layout(rect=(0.0, 0.0, 1.0, top))
    save_figure(fig, path, dpi=100)
    plt.close(fig)


def plot_work_precision(
    path: Path,
    rows: list[dict],
    title: str,
    info: dict,
    xlabel: str = "achieved relative error (max over r_h, R_h, mu_c)",
) -> Path:
    """Log-log work-precision plot (time against achieved error), one panel per state.

    Returns the path written.

    Parameters
    ----------
    path : Path
        The PNG file.
    rows : list of dict
        The study's rows.
    title : str
        The figure's title.
    info : dict
        The machine's description.
    xlabel : str
        The error axis label.
    """
    plt = _pyplot()
    states = list(dict.fromkeys(r["state"] for r in rows))
    fig, axs = plt.subplots(1, len(states), figsize=(6.5 * len(states), 6.0), squeeze=False)
    for ax, stt in zip(axs[0], states, strict=True):
        _panel(ax, [r for r in rows if r["state"] == stt])
        ax.set(xlabel=xlabel, ylabel="median wall time per solve (s)", title=stt)
        ax.grid(True, which="both", alpha=0.3)
        ax.margins(*MARGINS)
    fig.suptitle(
        f"{title}  (labels: requested tolerance; {info['cpus']} cpus, "
        f"python {info['python']}, {info['repeats']} repeats)",
        fontsize=10,
    )
    _legend_below_and_save(fig, axs[0], path)
    return path


def _panel(ax, sub):
    """The curves of one state: time against error per method, the floor as a line."""
    for m in dict.fromkeys(r["method"] for r in sub):
        pts = [r for r in sub if r["method"] == m and math.isfinite(r["time_s"])]
        if m.startswith("Hookean"):
            if pts:  # one legend entry for every panel; the panel's value on the line
                t = pts[0]["time_s"]
                ax.axhline(t, color="k", ls=":", lw=1, label=m)
                ax.annotate(
                    f"{t * 1e6:.0f} us",
                    (0.01, t),
                    xycoords=("axes fraction", "data"),
                    xytext=(0, 3),
                    textcoords="offset points",
                    fontsize=LABEL_FONT + 1,
                )
            continue
        pts = [r for r in pts if math.isfinite(r["error"])]
        if not pts:
            continue
        err = [max(r["error"], 1e-16) for r in pts]
        (ln,) = ax.loglog(err, [r["time_s"] for r in pts], "o-", ms=4, label=m)
        for r, e in zip(pts, err, strict=True):
            ax.annotate(
                f"{r['tol']:.0e}",
                (e, r["time_s"]),
                fontsize=LABEL_FONT,
                color=ln.get_color(),
                xytext=(3, 3),
                textcoords="offset points",
            )


def plot_stepping(path: Path, rows: list[dict]) -> Path:
    """Event-time errors against ``push.dt`` and ``solver.rtol``; returns the path.

    Parameters
    ----------
    path : Path
        The PNG file.
    rows : list of dict
        The stepping study's rows.

    Returns
    -------
    Path
    """
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.2))
    styles = {
        ("quasi-static", "release_err_s"): ("o", "-", 9, "none"),
        ("quasi-static", "ejection_err_s"): ("s", "--", 6, "none"),
        ("rate-dependent (IDA)", "release_err_s"): ("^", "-", 5, None),
        ("rate-dependent (IDA)", "ejection_err_s"): ("v", "--", 5, None),
    }
    for model in dict.fromkeys(r["model"] for r in rows):
        by_dt = {r["dt"]: r for r in rows if r["model"] == model and r["rtol"] == 1e-8}
        by_rt = {r["rtol"]: r for r in rows if r["model"] == model and r["dt"] == 0.02}
        for key in ("release_err_s", "ejection_err_s"):
            mk, ls, ms, fc = styles[(model, key)]
            lab = f"{model}: {key.split('_')[0]} time"
            for ax, series in ((a, by_dt), (b, by_rt)):
                xs = sorted(series)
                ax.loglog(
                    xs,
                    [max(series[x][key], 1e-16) for x in xs],
                    marker=mk,
                    ls=ls,
                    ms=ms,
                    mfc=fc,
                    label=lab,
                )
    a.set(
        xlabel="output step push.dt (s)",
        ylabel="|error| in event time (s)",
        title="event times vs output step (solver.rtol = 1e-8)",
    )
    b.set(
        xlabel="solver.rtol",
        ylabel="|error| in event time (s)",
        title="event times vs tolerance (push.dt = 0.02 s)",
    )
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.margins(*MARGINS)
    fig.suptitle(
        "classic push (r_c = 0.4, mu_s 0.6 / mu_k 0.45); reference: rtol = 1e-11. "
        "Quasi-static: ejection at the release instant, so both errors coincide",
        fontsize=9,
    )
    _legend_below_and_save(fig, (a, b), path, ncol=2)
    return path
