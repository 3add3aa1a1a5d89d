"""The paper's figure set (Meng et al., Figs. 6-9 and 12-17) and extras, as PNG.

Each figure has a pure data function (:mod:`.data`: plain floats and numpy
arrays, no matplotlib) and a drawing function (:mod:`.paper`, :mod:`.extras`)
returning a matplotlib ``Figure``, so tests can check what is plotted against
the model; :data:`FIGURES` pairs them by file name and :func:`make_figures`
writes the set (``ctrt-sim figures``). Conventions follow the paper: lengths in
coin radii R_c, tensions in T0 = 4 G h0, sheet rim at r_m = 1.2.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import CtrtError
from ..output._mpl import freeze_layout
from ..output.writers import save_figure
from ._draw import figure, plot_validity
from .curves import (
    crossings,
    fold_end,
    mu_vs_rh,
    profile_state,
    release_locus,
    rh_vs_rc,
    shared_curves,
)
from .data import (
    fig06_data,
    fig12_data,
    fig13_data,
    fig14_data,
    fig15_data,
    fig16_data,
    fig17_data,
    materials,
    materials_mu_data,
    materials_profile_data,
    materials_release_data,
    materials_rh_data,
    profiles_data,
    timeline_data,
)
from .extras import (
    build_materials_mu,
    build_materials_profiles,
    build_materials_release,
    build_materials_rh,
    build_timeline,
)
from .paper import (
    build_fig06,
    build_fig07,
    build_fig08,
    build_fig09,
    build_fig12,
    build_fig13,
    build_fig14,
    build_fig15,
    build_fig16,
    build_fig17,
)
from .runaway import build_runaway, runaway_data

__all__ = [
    "FIGURES",
    "crossings",
    "figure",
    "fold_end",
    "make_figures",
    "materials",
    "mu_vs_rh",
    "plot_validity",
    "profile_state",
    "release_locus",
    "rh_vs_rc",
]

DPI = 120  # the PNGs' resolution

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
    "extra_runaway": (runaway_data, build_runaway),
}


def make_figures(out, names=None, log=None, on_error=None) -> list[Path]:
    """Write the figures ``names`` (default: all of :data:`FIGURES`) as ``out/NAME.png``;
    returns the paths written. Data shared by several figures is computed once (the
    figures of one data function, and the curves two data functions both draw), and
    each figure is laid out once and drawn once, when it is saved.

    A model failure (:class:`CtrtError`) in one figure is passed to ``on_error(name,
    err)`` and the others are still made; without ``on_error`` it is raised.

    Parameters
    ----------
    out : str or Path
        The output folder.
    names : list of str, optional
        Keys of :data:`FIGURES`.
    log : callable, optional
        ``log(path)`` after each file.
    on_error : callable, optional
        ``on_error(name, err)``.

    Returns
    -------
    list of Path
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cache: dict = {}
    written = []
    with shared_curves():  # a curve two figures draw is solved once
        for name in names or FIGURES:
            data_fn, build_fn = FIGURES[name]
            try:
                if data_fn not in cache:
                    cache[data_fn] = data_fn()
                fig = build_fn(cache[data_fn])
                freeze_layout(fig, DPI)
                p = save_figure(fig, out / f"{name}.png", dpi=DPI)
            except CtrtError as err:
                if on_error is None:
                    raise
                on_error(name, err)
                continue
            written.append(p)
            if log:
                log(p)
    return written
