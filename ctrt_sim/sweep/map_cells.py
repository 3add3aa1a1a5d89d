"""The map's cells: for one material, the release tension and the outcome of every
``(r_c, mu_s)`` (:func:`release_map`, what each outcome means: :mod:`ctrt_sim.sweep.map`),
and a block of whole ``r_c`` columns as one task of a pool or a cluster."""

from __future__ import annotations

import time

import numpy as np

from ..errors import CtrtError, NoEquilibriumError
from ..model import capstan
from ..model.batch import release_tension_batch, rim_radius_batch
from ..model.catalog import get_material
from ..model.equilibrium import release_state, rest_friction
from ..model.limit_point import beyond_model
from .map_csv import _csv_row_texts

OUTCOMES = ("holds", "cannot_hold", "beyond_limit", "not_realizable", "failed")


def _batch(rc, mu, mat, r_m, rtol):
    """release_tension_batch (which solves in parts where the shared-step integrator gives
    up, as it can next to a locking stretch); the points it could not solve fall back to
    the scalar solver, and stay ``failed`` only where that fails too."""
    out = release_tension_batch(rc, mu, material=mat, r_m=r_m, rtol=rtol)
    for k in np.flatnonzero(out["failed"]):
        one = _scalar_point(float(rc[k]), float(mu[k]), mat, r_m, rtol)
        for key, v in one.items():
            out[key][k] = v[0]
    return out


def _scalar_point(rc, mu, mat, r_m, rtol):
    one = {k: np.array([np.nan]) for k in ("T_release", "mu_rest", "r_h", "R_h")}
    one.update(r_c=np.array([rc]), mu_s=np.array([mu]))
    one["holds"], one["failed"] = np.array([False]), np.array([False])
    try:
        one["mu_rest"][0] = rest_friction(rc, material=mat, r_m=r_m, rtol=rtol)
        s = release_state(rc, mu, material=mat, r_m=r_m, rtol=rtol)
        one["T_release"][0], one["r_h"][0], one["R_h"][0] = s.T_ext, s.r_h, s.R_h
        one["holds"][0] = True
    except NoEquilibriumError:
        one["holds"][0] = bool(capstan.holds_at_rest(one["mu_rest"][0], mu))
    except CtrtError:
        one["failed"][0] = True
    return one


def release_map(r_c, mu_s, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """The map for one material on the grid ``r_c`` (columns) x ``mu_s`` (rows).

    Returns a dict of ``(len(mu_s), len(r_c))`` arrays: ``r_c, mu_s, T_release`` (T0, nan
    unless ``outcome == "holds"``), ``mu_rest`` (``mu_c`` at rest), ``r_h, R_h, R_rim``
    (coin radii, at release) and ``outcome`` (strings, see :data:`OUTCOMES`).

    Parameters
    ----------
    r_c, mu_s : array_like
        The grid's columns and rows.
    material, r_m, rtol
        As for :func:`ctrt_sim.equilibrium`.

    Returns
    -------
    dict of ndarray
    """
    mat = get_material(material)
    R, M = np.meshgrid(np.asarray(r_c, float), np.asarray(mu_s, float))
    locked = beyond_model(mat, R, r_m)
    shape = R.shape
    res = {k: np.full(shape, np.nan) for k in ("T_release", "mu_rest", "r_h", "R_h", "R_rim")}
    outcome = np.full(shape, "beyond_limit", dtype=object)
    free = ~locked
    if free.any():
        b = _batch(R[free], M[free], mat, r_m, rtol)
        for k in ("T_release", "mu_rest", "r_h", "R_h"):
            res[k][free] = b[k]
        T = b["T_release"]
        holds_at_rest = capstan.holds_at_rest(b["mu_rest"], b["mu_s"])
        oc = np.where(
            b["failed"],
            "failed",
            np.where(
                ~holds_at_rest,
                "cannot_hold",
                np.where(np.isfinite(T), "holds", "not_realizable"),
            ),
        )
        outcome[free] = oc
        res["R_rim"][free] = rim_radius_batch(b["r_h"], b["R_h"], material=mat, r_m=r_m, rtol=rtol)
    res["T_release"] = np.where(outcome == "holds", res["T_release"], np.nan)
    res.update(r_c=R, mu_s=M, outcome=outcome)
    return res


def _solve_columns(model, params, cols, spec):
    """One task of a parallel map: ``release_map`` on the r_c columns ``cols`` (indices,
    contiguous), with the unit columns; ``(data, seconds)``."""
    t = time.perf_counter()
    mat = get_material(model, **params)
    rc = [spec.r_c[j] for j in cols]
    d = _with_units(release_map(rc, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol), spec)
    return d, time.perf_counter() - t


def _columns(model, params, cols, spec):
    """One task of a map on Dask: :func:`_solve_columns`, and the chunk's map.csv lines,
    formatted there too: ``(data, rows, seconds)``, one text per ``mu_s`` row (that
    row's lines for these columns, each ended by ``CRLF``)."""
    d, seconds = _solve_columns(model, params, cols, spec)
    return d, _csv_row_texts(repr(get_material(model, **params)), d), seconds


def _with_units(d, spec):
    """``d`` with the release tension in N/m and the pull on the held edge, with ``[units]``."""
    T0 = spec.T0_N_per_m
    if T0 is not None:
        d["T_release_N_per_m"] = d["T_release"] * T0
        d["edge_force_N"] = capstan.edge_force_N(
            d["T_release"], T0, d["R_rim"], spec.units["coin_radius_mm"]
        )
    return d
