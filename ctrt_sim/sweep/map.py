"""The "will the trick work?" map: over ``(r_c, mu_s)``, for each material, whether the
pocket can hold the coin at rest and, where it can, the edge tension that releases it.

Requested by a ``[map]`` table in a sweep file (see :mod:`ctrt_sim.sweep.spec`)::

    [map]
    r_c = { from = 0.1, to = 0.7, num = 100 }    # or a list of values
    mu_s = { from = 0.2, to = 1.4, num = 100 }
    materials = ["hookean", "neo-hookean", { model = "mooney-rivlin", C01_over_C10 = 0.1 },
                 { model = "gent", J_m = 30 }]  # default: these four
    r_m = 1.2      # material radius of the held edge (default 1.2)
    rtol = 1e-8    # solver tolerance (default 1e-8)

Every point is solved with the vectorised :func:`ctrt_sim.model.batch.release_tension_batch`
(region 2 alone decides ``mu_c``), not one scene run per point. A point is one of

- ``holds``: ``mu_c(r_c, T_ext = 0) <= mu_s``; ``T_release`` is where ``mu_c = mu_s``;
- ``cannot_hold``: ``mu_c`` at rest already exceeds ``mu_s``: the rubber slips at once;
- ``beyond_limit``: the stretch on the coin ``1/r_c`` is past the material's locking
  stretch (Gent): no such sheet exists;
- ``not_realizable``: the pocket holds at rest but the state at release is not physical
  (Hookean fold with ``R' >= 0`` in region 2, paper Sect. 2.1.3);
- ``failed``: the solver gave up (reported, never silently dropped).

Units: ``T0 = 4 G h0``. With ``[units]`` the tension is also given in N/m and as the
total pull on the held edge, ``F = T_ext * T0 * 2 pi R(r_m)``, where ``R(r_m)`` is the
deformed radius of the held edge taken from the region-3 solution at release (the same
definition as the ``edge_force_N`` column of a scene run). The cruder estimate
``R(r_m) ~ r_m R_c`` would undercount ``F`` by a factor 1.2 to 2.3 over the paper's range
because region 3 is strongly stretched near release.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._checks import RTOL_RANGE, fmt
from ..errors import CtrtError, NoEquilibriumError, SolverError
from ..model import capstan
from ..model.batch import release_tension_batch, rim_radius_batch
from ..model.equilibrium import release_state, rest_friction
from ..model.materials import MATERIALS, get_material
from ..sim._schema import MODEL_PARAMS
from ._values import range_values

PAPER_RC_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
PAPER_MU_LATEX_AL = 1.1  # ... "latex on aluminum ... as high as 1.1" (paper ref. 16)

DEFAULT_MATERIALS = (
    ("hookean", {}),
    ("neo-hookean", {}),
    ("mooney-rivlin", {"C01_over_C10": 0.1}),
    ("gent", {"J_m": 30.0}),
)
MAP_KEYS = ("r_c", "mu_s", "materials", "r_m", "rtol", "mark")
MAX_MAP_POINTS = 1_000_000
PARALLEL_MIN_POINTS = 40_000  # below this a process pool costs more than it saves (~0.5 s)
OUTCOMES = ("holds", "cannot_hold", "beyond_limit", "not_realizable", "failed")
MAP_COLUMNS = [
    "material",
    "r_c",
    "mu_s",
    "outcome",
    "mu_rest",
    "T_release_T0",
    "r_h",
    "R_h",
    "R_rim",
    "T_release_N_per_m",
    "edge_force_N",
]


@dataclass(frozen=True)
class MapSpec:
    """A validated ``[map]`` table (plus the sweep's ``[units]``, if any)."""

    r_c: tuple[float, ...]
    mu_s: tuple[float, ...]
    materials: tuple[tuple[str, dict], ...] = DEFAULT_MATERIALS
    r_m: float = 1.2
    rtol: float = 1e-8
    units: dict | None = None
    mark: tuple[float, float] | None = None  # (r_c, mu_s) to star and quote on every panel

    @property
    def T0_N_per_m(self) -> float | None:
        u = self.units
        return None if not u else capstan.T0_N_per_m(u["shear_modulus_MPa"], u["thickness_mm"])


@dataclass
class MapResult:
    """Arrays of shape ``(len(mu_s), len(r_c))`` per material label."""

    spec: MapSpec
    labels: list[str]
    data: dict[str, dict] = field(default_factory=dict)
    seconds: dict[str, float] = field(default_factory=dict)
    marks: dict[str, dict] = field(default_factory=dict)  # values at spec.mark
    wall_s: float = 0.0
    workers: int = 1


def material_label(model: str, params: dict) -> str:
    """How a material is named in the map (``repr`` of the material object)."""
    return repr(get_material(model, **params))


# ----------------------------------------------------------------------------- parsing


def parse_values(where: str, spec, errs: list, *, positive=False, lo=None, hi=None):
    """A list of numbers, or ``{from, to, num[, scale]}``; appends problems to ``errs``."""
    vals = range_values(where, spec, errs) if isinstance(spec, dict) else spec
    if vals is None:
        return None
    if not isinstance(vals, list) or not vals:
        errs.append(f"{where} = {fmt(spec)}: must be a non-empty list or {{ from, to, num }}")
        return None
    out = []
    for v in vals:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append(f"{where} = {fmt(spec)}: every value must be a finite number")
            return None
        if (lo is not None and v <= lo) or (hi is not None and v >= hi) or (positive and v < 0):
            rng = f"in ({lo:g}, {hi:g})" if hi is not None else ">= 0"
            errs.append(f"{where}: value {v!r} must be {rng}")
            return None
        out.append(float(v))
    if len(set(out)) != len(out):
        errs.append(f"{where}: repeats a value")
        return None
    return tuple(sorted(out))


def parse_map(table, errs: list, units: dict | None) -> MapSpec | None:
    """Validate the ``[map]`` table; problems go to ``errs`` as ``map.key ...`` lines."""
    import difflib

    if not isinstance(table, dict):
        errs.append(f"map = {fmt(table)}: must be a table [map]")
        return None
    n0 = len(errs)
    for k in table:
        if k not in MAP_KEYS:
            m = difflib.get_close_matches(k, MAP_KEYS, n=1, cutoff=0.6)
            hint = f" (did you mean '{m[0]}'?)" if m else ""
            errs.append(f"map.{k}: unknown key{hint}; allowed: {', '.join(MAP_KEYS)}")
    rc = mu = None
    for k in ("r_c", "mu_s"):
        if k not in table:
            errs.append(f"map.{k}: missing (e.g. {k} = {{ from = 0.2, to = 0.5, num = 100 }})")
    if "r_c" in table:
        rc = parse_values("map.r_c", table["r_c"], errs, lo=0.0, hi=1.0)
    if "mu_s" in table:
        mu = parse_values("map.mu_s", table["mu_s"], errs, positive=True)
    mats = DEFAULT_MATERIALS
    if "materials" in table:
        mats = _parse_materials(table["materials"], errs)
    r_m = table.get("r_m", 1.2)
    rc_max = max(rc) if rc else 0.0
    if isinstance(r_m, bool) or not isinstance(r_m, (int, float)) or not math.isfinite(r_m):
        errs.append(f"map.r_m = {fmt(r_m)}: must be a finite number (coin radii)")
    elif not r_m > rc_max:
        errs.append(f"map.r_m = {fmt(r_m)}: must be > the largest r_c = {rc_max:g}")
    rtol = table.get("rtol", 1e-8)
    lo, hi = RTOL_RANGE
    if isinstance(rtol, bool) or not isinstance(rtol, (int, float)) or not lo <= rtol <= hi:
        errs.append(f"map.rtol = {fmt(rtol)}: must be a number in [{lo:g}, {hi:g}]")
    if rc and mu and len(rc) * len(mu) * max(1, len(mats or ())) > MAX_MAP_POINTS:
        errs.append(
            f"map: {len(rc)} x {len(mu)} x {len(mats or ())} points; at most {MAX_MAP_POINTS}"
        )
    mark = table.get("mark")
    if mark is not None:
        ok = (
            isinstance(mark, list)
            and len(mark) == 2
            and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in mark)
            and 0 < mark[0] < 1
            and mark[1] >= 0
        )
        if not ok:
            errs.append(f"map.mark = {fmt(mark)}: must be [r_c, mu_s] with 0 < r_c < 1")
        else:
            mark = (float(mark[0]), float(mark[1]))
    if len(errs) > n0:
        return None
    return MapSpec(rc, mu, mats, float(r_m), float(rtol), units, mark)


def _parse_materials(v, errs):
    import difflib

    if not isinstance(v, list) or not v:
        errs.append(
            f"map.materials = {fmt(v)}: must be a non-empty list of names or "
            '{ model = "gent", J_m = 30 } tables'
        )
        return None
    out = []
    for i, m in enumerate(v):
        where = f"map.materials[{i}]"
        if isinstance(m, str):
            model, params = m, {}
        elif isinstance(m, dict):
            model = m.get("model")
            params = {k: x for k, x in m.items() if k != "model"}
            if not isinstance(model, str):
                errs.append(f"{where} = {fmt(m)}: needs model = one of {', '.join(MATERIALS)}")
                continue
        else:
            errs.append(f"{where} = {fmt(m)}: must be a material name or a table")
            continue
        if model not in MATERIALS:
            s = difflib.get_close_matches(model, list(MATERIALS), n=1, cutoff=0.6)
            hint = f" (did you mean '{s[0]}'?)" if s else ""
            errs.append(f"{where} = {model!r}: must be one of {', '.join(MATERIALS)}{hint}")
            continue
        for k, x in params.items():
            if k not in MODEL_PARAMS.get(model, ()):
                allowed = ", ".join(MODEL_PARAMS.get(model, ())) or "none"
                errs.append(f"{where}.{k}: not a parameter of {model!r} (allowed: {allowed})")
                break
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                errs.append(f"{where}.{k} = {fmt(x)}: must be a number")
                break
        else:
            try:
                get_material(model, **params)
            except CtrtError as e:
                errs.append(f"{where}: {e}")
                continue
            if model == "mooney-rivlin" and not params:
                params = {"C01_over_C10": 0.1}
            if model == "gent" and not params:
                params = {"J_m": 30.0}
            out.append((model, {k: float(x) for k, x in params.items()}))
    labels = [material_label(*m) for m in out]
    if len(set(labels)) != len(labels):
        errs.append("map.materials: lists the same material twice")
    return tuple(out)


# ----------------------------------------------------------------------------- solving


def _batch(rc, mu, mat, r_m, rtol):
    """release_tension_batch, splitting the batch when the shared-step integrator gives up
    (it can, for elements next to a locking stretch); single points fall back to the
    scalar solver. Adds ``failed`` (bool array)."""
    try:
        out = release_tension_batch(rc, mu, material=mat, r_m=r_m, rtol=rtol)
        out["failed"] = np.zeros(rc.shape, bool)
        return out
    except SolverError:
        if rc.size > 1:
            cols = np.unique(rc)
            if cols.size > 1:
                cut = rc < cols[cols.size // 2]
            else:
                cut = np.arange(rc.size) < rc.size // 2
            a = _batch(rc[cut], mu[cut], mat, r_m, rtol)
            b = _batch(rc[~cut], mu[~cut], mat, r_m, rtol)
            out = {}
            for k in a:
                v = np.empty(rc.shape, dtype=a[k].dtype)
                v[cut], v[~cut] = a[k], b[k]
                out[k] = v
            return out
    return _scalar_point(float(rc[0]), float(mu[0]), mat, r_m, rtol)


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
        one["holds"][0] = bool(one["mu_rest"][0] <= mu)
    except CtrtError:
        one["failed"][0] = True
    return one


def release_map(r_c, mu_s, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """The map for one material on the grid ``r_c`` (columns) x ``mu_s`` (rows).

    Returns a dict of ``(len(mu_s), len(r_c))`` arrays: ``r_c, mu_s, T_release`` (T0, nan
    unless ``outcome == "holds"``), ``mu_rest`` (``mu_c`` at rest), ``r_h, R_h, R_rim``
    (coin radii, at release) and ``outcome`` (strings, see :data:`OUTCOMES`).
    """
    mat = get_material(material)
    R, M = np.meshgrid(np.asarray(r_c, float), np.asarray(mu_s, float))
    locked = ~mat.top_within_limit(R)
    shape = R.shape
    res = {k: np.full(shape, np.nan) for k in ("T_release", "mu_rest", "r_h", "R_h", "R_rim")}
    outcome = np.full(shape, "beyond_limit", dtype=object)
    free = ~locked
    if free.any():
        b = _batch(R[free], M[free], mat, r_m, rtol)
        for k in ("T_release", "mu_rest", "r_h", "R_h"):
            res[k][free] = b[k]
        T = b["T_release"]
        holds_at_rest = b["mu_rest"] <= b["mu_s"]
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


def _columns(model, params, cols, spec):
    """One task of a parallel map: ``release_map`` on the r_c columns ``cols`` (indices)."""
    t = time.perf_counter()
    mat = get_material(model, **params)
    rc = [spec.r_c[j] for j in cols]
    d = release_map(rc, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol)
    return d, time.perf_counter() - t


def _solve_parallel(spec: MapSpec, workers: int) -> dict:
    """``{(model, params) index: (data, seconds)}``: every material's columns split into
    ``workers`` interleaved sets (small r_c, the costly columns, spread evenly) and solved
    on a process pool. Elements are solved independently, so the result equals the
    serial one exactly."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    n = len(spec.r_c)
    chunks = [list(range(j, n, workers)) for j in range(min(workers, n))]
    ctx = mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn")
    out = {}
    with ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        futs = {
            (i, k): pool.submit(_columns, model, params, cols, spec)
            for i, (model, params) in enumerate(spec.materials)
            for k, cols in enumerate(chunks)
        }
        for i in range(len(spec.materials)):
            parts = [futs[(i, k)].result() for k in range(len(chunks))]
            data = {}
            for key in parts[0][0]:
                first = parts[0][0][key]
                v = np.empty((len(spec.mu_s), n), dtype=first.dtype)
                for (d, _), cols in zip(parts, chunks, strict=True):
                    v[:, cols] = d[key]
                data[key] = v
            out[i] = (data, sum(sec for _, sec in parts))
    return out


def compute_map(spec: MapSpec, workers: int | None = None) -> MapResult:
    """Solve the map for every material of ``spec``.

    Parameters
    ----------
    spec : MapSpec
        The validated ``[map]`` table.
    workers : int, optional
        Local processes. With more than one, and at least ``PARALLEL_MIN_POINTS`` points,
        the materials' ``r_c`` columns are shared out on a process pool (results are
        identical to a serial run); otherwise everything runs here.

    Returns
    -------
    MapResult
        ``seconds`` holds each material's compute time (summed over its workers),
        ``wall_s`` the time of the whole map.
    """
    t0 = time.perf_counter()
    res = MapResult(spec, [])
    n_points = len(spec.r_c) * len(spec.mu_s) * len(spec.materials)
    parallel = workers is not None and workers > 1 and n_points >= PARALLEL_MIN_POINTS
    solved = _solve_parallel(spec, workers) if parallel else {}
    res.workers = workers if parallel else 1
    T0 = spec.T0_N_per_m
    for i, (model, params) in enumerate(spec.materials):
        mat = get_material(model, **params)
        label = repr(mat)
        if i in solved:
            d, res.seconds[label] = solved[i]
        else:
            t = time.perf_counter()
            d = release_map(spec.r_c, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol)
            res.seconds[label] = time.perf_counter() - t
        if T0 is not None:
            d["T_release_N_per_m"] = d["T_release"] * T0
            d["edge_force_N"] = capstan.edge_force_N(
                d["T_release"], T0, d["R_rim"], spec.units["coin_radius_mm"]
            )
        res.labels.append(label)
        res.data[label] = d
        if spec.mark is not None:
            res.marks[label] = _mark(spec, mat, T0)
    res.wall_s = time.perf_counter() - t0
    return res


def _mark(spec, mat, T0):
    """The values at ``spec.mark`` for one material."""
    m = release_map([spec.mark[0]], [spec.mark[1]], material=mat, r_m=spec.r_m, rtol=spec.rtol)
    m = {k: v[0, 0] for k, v in m.items()}
    if T0 is not None:
        m["edge_force_N"] = capstan.edge_force_N(
            m["T_release"], T0, m["R_rim"], spec.units["coin_radius_mm"]
        )
    return m


# ----------------------------------------------------------------------------- writing


def _cell(v) -> str:
    if isinstance(v, str):
        return v
    v = float(v)
    return "" if not math.isfinite(v) else repr(v)


def write_map_csv(res: MapResult, path: Path) -> None:
    """One row per (material, r_c, mu_s); empty cells where a quantity is undefined."""
    import csv

    keys = [{"T_release_T0": "T_release"}.get(c, c) for c in MAP_COLUMNS[1:]]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(MAP_COLUMNS)
        for label in res.labels:
            d = res.data[label]
            n_mu, n_rc = d["r_c"].shape
            for i in range(n_mu):
                for j in range(n_rc):
                    w.writerow([label] + [_cell(d[k][i, j]) if k in d else "" for k in keys])
