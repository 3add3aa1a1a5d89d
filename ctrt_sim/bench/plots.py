"""Plots of the benchmark tables (matplotlib is imported only here)."""

from __future__ import annotations

import math
from pathlib import Path

from ..output.writers import save_figure


def _save(fig, path: Path) -> None:
    """Lay out, write atomically, and free the figure."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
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
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    states = list(dict.fromkeys(r["state"] for r in rows))
    fig, axs = plt.subplots(1, len(states), figsize=(6.5 * len(states), 5.5), squeeze=False)
    for ax, stt in zip(axs[0], states, strict=True):
        sub = [r for r in rows if r["state"] == stt]
        for m in dict.fromkeys(r["method"] for r in sub):
            pts = [r for r in sub if r["method"] == m and math.isfinite(r["time_s"])]
            if m.startswith("Hookean"):
                if pts:
                    ax.axhline(
                        pts[0]["time_s"],
                        color="k",
                        ls=":",
                        lw=1,
                        label=f"{m}: {pts[0]['time_s'] * 1e6:.0f} us",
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
                    fontsize=6,
                    color=ln.get_color(),
                    xytext=(3, 3),
                    textcoords="offset points",
                )
        ax.set(
            xlabel=xlabel,
            ylabel="median wall time per solve (s)",
            title=stt,
        )
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(
        f"{title}  (labels: requested tolerance; {info['cpus']} cpus, "
        f"python {info['python']}, {info['repeats']} repeats)",
        fontsize=10,
    )
    _save(fig, path)
    return path


def plot_stepping(path: Path, rows: list[dict]) -> Path:
    """Event-time errors against ``push.dt`` and ``solver.rtol``; returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.8))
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
        ax.legend(fontsize=7)
    fig.suptitle(
        "classic push (r_c = 0.4, mu_s 0.6 / mu_k 0.45); reference: rtol = 1e-11. "
        "Quasi-static: ejection at the release instant, so both errors coincide",
        fontsize=9,
    )
    _save(fig, path)
    return path
