"""The data of each figure: one pure function per figure, plain floats and arrays.

``figNN_data()`` computes what paper Fig. NN shows (with the paper's parameters);
the ``materials_*`` and ``timeline`` functions compute the extras. The drawing
functions in :mod:`ctrt_sim.figures.paper` and :mod:`ctrt_sim.figures.extras`
take these dicts, so tests can check what is plotted against the model.
"""

from __future__ import annotations

import numpy as np

from .._checks import R_M_DEFAULT as R_M
from .._resources import scenario_path
from ..model.batch import equilibrium_batch
from ..model.catalog import shipped
from ..output.timeline import timeline_data as run_timeline
from ..sim.scene import load_scene
from ..sim.stepper import simulate
from .curves import crossings, mu_vs_rh, profile_state, release_loci, rh_curves, rh_vs_rc

PROFILE_RC = (0.5, 0.2)  # Figs. 7-9, 13, 14: panels (a) and (b)
TENSIONS = (0.0, 0.05, 0.10, 0.15, 0.20)  # "various" T_ext in T0, below T_max(0.5)
MODEL_TENSIONS = (0.0, 0.10)  # Figs. 13, 14: (a) and (b)
FIG12_RC = (0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7)
FIG16_RC = (0.2, 0.3, 0.5, 0.7)
FIG17_MU = (0.6, 0.8, 1.1)  # 1.1: latex on aluminium (paper ref. 16)
SCENE = "classic_quarter.toml"
CTRT_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
RELEASE_MU = (0.6, 1.1)  # the release loci's static frictions (1.1: latex on aluminium)
RELEASE_N = 60  # their points along r_c in [0.05, 0.95], before refinement


def materials():
    """The materials compared in the extras, every shipped model with its default
    parameters: ``[(name, material), ...]``."""
    return [(m.name, m) for m in shipped()]


def fig06_data(tensions=TENSIONS, r_m=R_M):
    """Fig. 6: Hookean ``R_h(r_c)`` for several ``T_ext``.

    Parameters
    ----------
    tensions : sequence of float
        The edge tensions of the curves (T0).
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    return dict(
        material="hookean",
        r_m=r_m,
        curves=rh_curves("hookean", tensions, r_m=r_m),
    )


def profiles_data(material="hookean", r_cs=PROFILE_RC, tensions=TENSIONS, r_m=R_M):
    """Figs. 7-9: profiles (``R``, tensions, thickness) for panels ``r_c`` x ``T_ext``.

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    r_cs, tensions : sequence of float
        The panels' ``r_c`` and the curves' ``T_ext`` (T0).
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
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
    """Fig. 12: Hookean ``mu_c(r_h)`` for several ``r_c``, with validity flags.

    Parameters
    ----------
    r_cs : sequence of float
        The curves' ``r_c``.
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    return dict(r_m=r_m, curves=[mu_vs_rh("hookean", rc, r_m=r_m) for rc in r_cs])


def models_profile_data(r_c, tensions=MODEL_TENSIONS, models=("hookean", "neo-hookean"), r_m=R_M):
    """Figs. 13 (``r_c = 0.5``), 14 (``r_c = 0.2``): ``R(r)`` of several models at
    each ``T_ext`` (one panel per tension).

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge.
    tensions : sequence of float
        One panel per ``T_ext`` (T0).
    models : sequence of str
        The materials compared.
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    mats = dict(materials())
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
    """Fig. 13: ``R(r)``, Hookean and neo-Hookean, ``r_c = 0.5``, ``T_ext = 0`` and ``0.10 T0``."""
    return models_profile_data(0.5, r_m=r_m)


def fig14_data(r_m=R_M):
    """Fig. 14: as Fig. 13 at ``r_c = 0.2``."""
    return models_profile_data(0.2, r_m=r_m)


def fig15_grid():
    """Fig. 15's ``r_c``: geometric from 1e-4 to 0.2 (``R_h`` rises like ``sqrt(r_c)``
    there), then even steps of 0.01 to 1.

    Returns
    -------
    ndarray
        Increasing ``r_c`` values.
    """
    return np.unique(np.concatenate([np.geomspace(1e-4, 0.2, 110), np.linspace(0.2, 1.0, 81)]))


def fig15_data(r_m=R_M, T_ext=0.0, band=CTRT_RANGE, limit=0.2):
    """Fig. 15: ``R_h(r_c)``, Hookean and neo-Hookean, on one grid, their relative
    difference ``(neo - Hookean) / Hookean`` and what the caption states.

    Parameters
    ----------
    r_m, T_ext : float
        Held edge and edge tension.
    band : tuple of float
        The ``r_c`` range of the trick (paper: 0.2 < r_c < 0.5).
    limit : float
        The paper's bound on the difference (20 %).

    Returns
    -------
    dict
        ``T_ext, r_m, hookean, neo`` (curves as :func:`rh_vs_rc`), ``r_c, rel_diff,
        R_h_hk`` on the common grid, ``band, limit``, ``max_diff_band`` (largest
        ``|rel_diff|`` on the band, at ``r_c_max_diff``) and ``r_c_cross`` (the largest
        ``r_c`` where ``|rel_diff|`` crosses ``limit``; ``nan`` if it never does).
    """
    grid = fig15_grid()
    h = rh_vs_rc("hookean", T_ext, r_m=r_m, grid=grid)
    nh = rh_vs_rc("neo-hookean", T_ext, r_m=r_m, grid=grid)
    x = np.intersect1d(h["r_c"], nh["r_c"])
    Rh = np.interp(x, h["r_c"], h["R_h"])
    rel = (np.interp(x, nh["r_c"], nh["R_h"]) - Rh) / Rh
    inb = np.flatnonzero((x >= band[0]) & (x <= band[1]))
    k = inb[np.argmax(np.abs(rel[inb]))]
    a = np.abs(rel) - limit
    up = np.flatnonzero((a[:-1] > 0) & (a[1:] <= 0))
    cross = float("nan")
    if up.size:
        i = up[-1]
        cross = float(x[i] + a[i] / (a[i] - a[i + 1]) * (x[i + 1] - x[i]))
    return dict(
        T_ext=T_ext,
        r_m=r_m,
        hookean=h,
        neo=nh,
        r_c=x,
        rel_diff=rel,
        R_h_hk=Rh,
        band=tuple(band),
        limit=limit,
        max_diff_band=float(abs(rel[k])),
        r_c_max_diff=float(x[k]),
        r_c_cross=cross,
    )


def fig16_data(r_cs=FIG16_RC, r_m=R_M):
    """Fig. 16: ``mu_c(r_h)`` for several ``r_c``, Hookean and neo-Hookean.

    Parameters
    ----------
    r_cs : sequence of float
        The curves' ``r_c``.
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    return dict(
        r_m=r_m,
        hookean=[mu_vs_rh("hookean", rc, r_m=r_m) for rc in r_cs],
        neo=[mu_vs_rh("neo-hookean", rc, r_m=r_m) for rc in r_cs],
    )


def fig17_data(tensions=TENSIONS, mus=FIG17_MU, r_m=R_M, material="neo-hookean"):
    """Fig. 17: neo-Hookean ``R_h(r_c)`` at several ``T_ext`` (solid) and the
    stability limits ``mu_c = mu`` (dashed), with their crossings (release points).

    Parameters
    ----------
    tensions : sequence of float
        The curves' ``T_ext`` (T0).
    mus : sequence of float
        The friction coefficients of the stability limits.
    r_m : float
        The held edge.
    material : str or Material
        The sheet's material.

    Returns
    -------
    dict
    """
    curves = rh_curves(material, tensions, r_m=r_m)
    loci = release_loci(material, mus, r_m=r_m)
    cross = [
        dict(T_ext=c["T_ext"], mu=lo["mu"], point=crossings(lo, c["T_ext"]))
        for lo in loci
        for c in curves
        if c["T_ext"] > 0
    ]
    return dict(material=material, r_m=r_m, curves=curves, loci=loci, crossings=cross)


# ---------------------------------------------------------------------- extras


def materials_rh_data(tensions=(0.0, 0.10), r_m=R_M):
    """Extra: ``R_h(r_c)`` for every shipped material, one panel per ``T_ext``.

    Parameters
    ----------
    tensions : sequence of float
        One panel per ``T_ext`` (T0).
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    curves = {k: rh_curves(m, tensions, r_m=r_m) for k, m in materials()}
    return dict(
        r_m=r_m,
        panels=[
            dict(T_ext=T, curves={k: c[i] for k, c in curves.items()})
            for i, T in enumerate(tensions)
        ],
    )


def materials_mu_data(r_cs=(0.5, 0.3), r_m=R_M):
    """Extra: ``mu_c(r_h)`` for every shipped material, one panel per ``r_c``.

    Parameters
    ----------
    r_cs : sequence of float
        One panel per ``r_c``.
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    return dict(
        r_m=r_m,
        panels=[
            dict(r_c=rc, curves={k: mu_vs_rh(m, rc, r_m=r_m) for k, m in materials()})
            for rc in r_cs
        ],
    )


def release_lines(material, mus=RELEASE_MU, r_m=R_M, n=RELEASE_N):
    """The release loci ``T_release(r_c)`` at each static friction ``mus`` on ``0.05 <=
    r_c <= 0.95`` (:func:`release_loci`): the materials' release figure and the runaway
    figure draw the same ones, solved once in a run (:func:`shared_curves`).

    Parameters
    ----------
    material : str or Material
        The sheet.
    mus : sequence of float
        The static frictions.
    r_m : float
        The held edge.
    n : int
        Points along ``r_c`` before refinement.

    Returns
    -------
    list of dict
    """
    return release_loci(material, mus, r_m=r_m, n=n, lo=0.05, hi=0.95)


def materials_release_data(mus=RELEASE_MU, r_m=R_M, n=RELEASE_N):
    """Extra: release tension ``T_release(r_c)`` (``mu_c = mu_s``) for every shipped
    material (:func:`release_lines`) and the largest tension a fold carries,
    ``T_max(r_c)``.

    Parameters
    ----------
    mus : sequence of float
        One panel per static friction.
    r_m : float
        The held edge.
    n : int
        Points along ``r_c`` before refinement.

    Returns
    -------
    dict
    """
    out = dict(r_m=r_m, mus=mus, release={}, tmax={})
    r_c = np.linspace(0.05, 0.95, n)
    for k, m in materials():
        tm = equilibrium_batch(r_c, 0.0, material=m, r_m=r_m)["T_max"]
        ok = np.isfinite(tm) & m.top_within_limit(r_c)
        out["tmax"][k] = dict(r_c=r_c[ok], T_max=tm[ok])
        out["release"][k] = release_lines(m, mus, r_m, n)
    return out


def materials_profile_data(r_cs=(0.5, 0.3), T_ext=0.10, r_m=R_M):
    """Extra: ``R(r)`` for every shipped material (like Figs. 13/14 (b)).

    Parameters
    ----------
    r_cs : sequence of float
        One panel per ``r_c``.
    T_ext : float
        The edge tension (T0).
    r_m : float
        The held edge.

    Returns
    -------
    dict
    """
    return dict(
        T_ext=T_ext,
        r_m=r_m,
        panels=[
            dict(
                r_c=rc,
                T_ext=T_ext,
                states={k: profile_state(m, rc, T_ext, r_m=r_m) for k, m in materials()},
            )
            for rc in r_cs
        ],
    )


def timeline_data(scene_path=None):
    """Extra: a simulated push (default: the shipped ``classic_quarter`` scene) as arrays
    (see :func:`ctrt_sim.output.timeline.timeline_data`)."""
    return run_timeline(simulate(load_scene(scene_path or scenario_path(SCENE))))
