"""Static plots of one equilibrium (matplotlib is imported only here, lazily)."""

from __future__ import annotations

from pathlib import Path

from .writers import save_figure


def plot_profile(e, path) -> Path:
    """``R(r)``, tensions and thickness of one state, regions marked.

    Parameters
    ----------
    e : Equilibrium
        The state to draw.
    path : str or Path
        A ``.png`` file (written atomically).

    Returns
    -------
    Path
        The file written.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    p = e.profile(300)
    fig = Figure(figsize=(13, 4), layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(1, 3)
    colors = {1: "tab:blue", 2: "tab:red", 3: "tab:green"}
    names = {1: "region 1 (on coin)", 2: "region 2 (under coin)", 3: "region 3 (to rim)"}
    for reg in (1, 2, 3):
        m = p.region == reg
        axs[0].plot(p.r[m], p.R[m], color=colors[reg], label=names[reg])
        axs[1].plot(p.r[m], p.T_r[m], color=colors[reg])
        axs[1].plot(p.r[m], p.T_phi[m], color=colors[reg], ls="--")
        axs[2].plot(p.r[m], p.thickness[m], color=colors[reg])
    axs[0].set(
        xlabel="undeformed radius r / R_c",
        ylabel="deformed radius R / R_c",
        title="deformation R(r)",
    )
    axs[0].legend(fontsize=8)
    axs[1].set(xlabel="r / R_c", ylabel="tension / T0", title="T_r (solid), T_phi (dashed)")
    axs[2].set(xlabel="r / R_c", ylabel="h / h0", title="thickness")
    fig.suptitle(
        f"{e.material!r}: r_c = {e.r_c:g}, T_ext = {e.T_ext:.4g} T0, r_m = {e.r_m:g}  ->  "
        f"r_h = {e.r_h:.4f}, R_h = {e.R_h:.4f}, mu_c = {e.mu_c:.4f}"
        + ("" if e.valid else f"  [NOT VALID: {e.reason}]"),
        fontsize=10,
    )
    return save_figure(fig, path, dpi=110)
