"""A design computed: every stretch's probabilities and pull quantiles over the samples.

The samples are drawn once (:func:`ctrt_sim.design.values.draw_all`) and the *same*
samples serve every stretch, so stretches are compared on equal footing. The stretches
are solved in fixed blocks of at most :data:`BLOCK` (block ``b`` of ``B`` holds the
stretches ``b, b + B, ...``; ``B`` depends on the number of stretches alone), each block's
tables in one batch (:mod:`ctrt_sim.design.tables`), so the numbers do not depend on
``--workers`` or on the executor: a worker redraws the samples from the seed.

Per sample: the pocket holds iff ``mu_s >= mu_rest(r_c)``; the release tension and
``R(r_m)`` come from the stretch's splines in ``s = sqrt(mu_s - mu_rest)``; the pull is
``T_release T0 2 pi R(r_m) R_c`` with ``T0 = 4 G h0`` (:func:`ctrt_sim.model.capstan.edge_force_N`);
``mu_k = (mu_k / mu_s) mu_s``. Which input drives the spread of the pull: ``log pull`` is
exactly the sum ``log G + log h0 + log d + f(mu_s) + const``, so with independent inputs
its variance is the sum of the terms' variances and each input's share (its first-order
Sobol index, exact for an additive function) is its term's variance over that sum, over
the samples that hold (``mu_k / mu_s`` does not enter the pull: share 0).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..model import capstan
from .tables import build_tables
from .values import UNCERTAIN, draw_all

BLOCK = 32  # stretches solved together at most
QUANTILES = (("p05", 0.05), ("p25", 0.25), ("p50", 0.5), ("p75", 0.75), ("p95", 0.95))
SHARE_KEYS = tuple(UNCERTAIN)


def blocks(n: int) -> list[list[int]]:
    """The fixed blocks of stretch indices for ``n`` stretches (interleaved, so that the
    costly strong stretches are spread over the blocks)."""
    nb = max(1, math.ceil(n / BLOCK))
    return [list(range(b, n, nb)) for b in range(nb)]


def _quantiles(x):
    if x.size == 0:
        return None
    q = np.quantile(x, [p for _, p in QUANTILES])
    return {k: float(v) for (k, _), v in zip(QUANTILES, q, strict=True)}


def _shares(smp, real, TR, values):
    """Each input's share of the variance of ``log pull`` over the samples ``real`` (a fixed
    input's term is constant: its share is 0, not rounding noise)."""
    pos = TR > 0
    if pos.sum() < 2:
        return None
    terms = {
        "coin.diameter_mm": np.log(smp["coin.diameter_mm"][real][pos]),
        "sheet.shear_modulus_MPa": np.log(smp["sheet.shear_modulus_MPa"][real][pos]),
        "sheet.thickness_mm": np.log(smp["sheet.thickness_mm"][real][pos]),
        "friction.static": np.log(TR[pos]),
    }
    var = {k: 0.0 if values[k].fixed else float(np.var(v)) for k, v in terms.items()}
    total = sum(var.values())
    if not total > 0:
        return None
    out = {k: var.get(k, 0.0) / total for k in SHARE_KEYS}
    return out


def evaluate(st, smp: dict, d) -> dict:
    """One stretch's entry of ``design.json`` from its tables and the samples.

    Parameters
    ----------
    st : Stretch
        The stretch's tables (:func:`ctrt_sim.design.tables.build_tables`).
    smp : dict of ndarray
        The samples (:func:`ctrt_sim.design.values.draw_all`).
    d : Design
        The design (goal, coin).

    Returns
    -------
    dict
        The entry (see :mod:`ctrt_sim.design`).
    """
    mu = smp["friction.static"]
    n = mu.size
    holds = np.zeros(n, bool) if st.locked else mu >= st.mu_rest
    s = np.sqrt(np.clip(mu - (0.0 if st.locked else st.mu_rest), 0.0, None))
    real = holds & (s <= st.s_limit) if st.s.size else np.zeros(n, bool)
    T = st.spline(st.T)(s[real]) if real.any() else np.zeros(0)
    R = st.spline(st.R_rim)(s[real]) if real.any() else np.zeros(0)
    G, h0 = smp["sheet.shear_modulus_MPa"][real], smp["sheet.thickness_mm"][real]
    T0 = capstan.T0_N_per_m(G, h0)
    pull = capstan.edge_force_N(T, T0, R, 0.5 * smp["coin.diameter_mm"][real])
    under = pull <= d.max_pull_N
    ok = under & (pull >= d.min_pull_N) if d.min_pull_N is not None else under
    n_hold = int(holds.sum())
    ejects = None
    if real.any():
        rho = np.interp(s[real], st.eject_s, st.eject_rho)
        ejects = float(np.mean(smp["friction.kinetic_ratio"][real] < rho))
    return {
        "r_c": st.r_c,
        "stretch": 1.0 / st.r_c,
        "circle_diameter_mm": 2.0 * st.r_c * d.coin_radius_mm,
        "mu_rest": None if st.locked else st.mu_rest,
        "beyond_model": bool(st.beyond),
        "p_hold": n_hold / n,
        "p_release": int(under.sum()) / n_hold if n_hold else None,
        "p_ok": int(ok.sum()) / n,
        "pull_N": _quantiles(pull),
        "T_release_N_per_m": _quantiles(T * T0),
        "ejects": ejects,
        "variance_share": _shares(smp, real, T * R, d.values) if real.any() else None,
        "p_not_realizable": (n_hold - int(real.sum())) / n_hold if n_hold else 0.0,
        "interp_rel_error": st.err,
        "note": _note(st, n_hold, real),
    }


def _note(st, n_hold, real) -> str:
    if st.beyond:
        return st.beyond
    if st.locked:
        return "beyond the material's locking stretch: no such sheet"
    if n_hold == 0:
        return f"cannot hold: every sampled mu_s is below mu_rest = {st.mu_rest:.4g}"
    if int(real.sum()) < n_hold:
        return "some releases are beyond the model's limit (not realizable): counted as not ok"
    return ""


def solve_block(d, indices, smp=None) -> list[dict]:
    """The entries of the stretches ``indices`` of design ``d`` (one block).

    Parameters
    ----------
    d : Design
        The design.
    indices : list of int
        Indices into ``d.r_c``.
    smp : dict, optional
        The samples (drawn from the seed when not given).

    Returns
    -------
    list of dict
        One entry per stretch, in the order of ``indices``.
    """
    if smp is None:
        smp = draw_all(d.values, d.samples, d.seed)
    mu = smp["friction.static"]
    tables = build_tables(
        [d.r_c[i] for i in indices], float(mu.min()), float(mu.max()), d.material, d.r_m, d.rtol
    )
    return [evaluate(st, smp, d) for st in tables]


def run_block(payload: dict, source: str) -> dict:
    """One task of an executor: ``payload = {"inputs": Design.inputs(), "block": [...]}``.

    Parameters
    ----------
    payload : dict
        The design's inputs and the block's stretch indices.
    source : str
        Named in messages.

    Returns
    -------
    dict
        ``{"status": "ok", "rows": [...], "seconds": ...}``.
    """
    from .spec import design_from_dict

    t = time.perf_counter()
    d = design_from_dict(payload["inputs"], source=source)
    rows = solve_block(d, payload["block"])
    return {"status": "ok", "rows": rows, "seconds": time.perf_counter() - t}
