"""The "will the trick work?" map: over ``(r_c, mu_s)``, for each material, whether the
pocket can hold the coin at rest and, where it can, the edge tension that releases it.

Requested by a ``[map]`` table in a sweep file (its grammar: :mod:`ctrt_sim.sweep.map_spec`).

Every point is solved with the vectorised :func:`ctrt_sim.model.batch.release_tension_batch`
(region 2 alone decides ``mu_c``), not one scene run per point. A point is one of

- ``holds``: ``mu_c(r_c, T_ext = 0) <= mu_s``; ``T_release`` is where ``mu_c = mu_s``;
- ``cannot_hold``: ``mu_c`` at rest already exceeds ``mu_s``: the rubber slips at once;
- ``beyond_limit``: the stretch on the coin ``1/r_c`` is past the material's locking
  stretch (Gent): no such sheet exists; or the material's edge tension peaks before
  the fold vanishes at that ``r_c`` (a limit point, :mod:`ctrt_sim.model.limit_point`);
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

import time
from dataclasses import dataclass, field

from ..model import capstan
from ..model.catalog import get_material
from .map_cells import OUTCOMES, _columns, _with_units, release_map  # noqa: F401 (re-exported)
from .map_csv import MAP_COLUMNS, map_csv_text, write_map_csv  # noqa: F401 (re-exported)
from .map_pool import (  # noqa: F401 (re-exported)
    DASK_CHUNK_POINTS,
    LOCAL_CHUNK_POINTS,
    MapChunkError,
    _join,
    _solve_dask,
    _solve_parallel,
    dask_chunks,
    local_chunks,
)
from .map_spec import DEFAULT_MATERIALS, MapSpec, material_label  # noqa: F401 (re-exported)

PAPER_RC_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
PAPER_MU_LATEX_AL = 1.1  # ... "latex on aluminum ... as high as 1.1" (paper ref. 16)

PARALLEL_MIN_POINTS = 40_000  # below this a process pool costs more than it saves (~0.5 s)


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
    executor: str = "local"  # or "dask": where the cells were solved
    csv_rows: dict[str, str] = field(default_factory=dict)  # map.csv rows formatted by a pool


def compute_map(
    spec: MapSpec,
    workers: int | None = None,
    *,
    client=None,
    solve=None,
    meanwhile=None,
    then=None,
) -> MapResult:
    """Solve the map for every material of ``spec``.

    Parameters
    ----------
    spec : MapSpec
        The validated ``[map]`` table.
    workers : int, optional
        Local processes. With more than one, and at least ``PARALLEL_MIN_POINTS`` points,
        the materials' ``r_c`` columns are shared out on a process pool (results are
        identical to a serial run), and so is formatting their map.csv rows; otherwise
        everything runs here.
    client : distributed.Client, optional
        Solve every chunk of the map (:func:`dask_chunks`) on this Dask cluster instead
        (``workers`` is then ignored); the results are identical to a local run.
    solve : callable, optional
        The task run for a chunk on the cluster, ``solve(model, params, cols, spec)``
        (default: the map's own; another one is for tests).
    meanwhile : callable, optional
        Called once, with no arguments, on a thread of this process while a local pool
        starts (work that does not need the map, such as importing what plots it; what it
        raises is raised here); not called otherwise.
    then : callable, optional
        Called once, in this process, with the result as soon as every cell is solved
        (such as drawing the map): a local pool formats the map.csv rows meanwhile, and
        ``csv_rows`` is filled in after it returns. What it raises is raised here.

    Returns
    -------
    MapResult
        ``seconds`` holds each material's compute time (summed over its workers),
        ``wall_s`` the time until every cell was solved, ``workers`` the processes (or
        cluster threads) it ran on.

    Raises
    ------
    MapChunkError
        On Dask: a chunk failed for good (retried, or its worker kept dying), or cells
        are missing; the message names the material and the ``r_c`` range.
    """
    t0 = time.perf_counter()
    res = MapResult(spec, [])
    n_points = len(spec.r_c) * len(spec.mu_s) * len(spec.materials)
    parallel = workers is not None and workers > 1 and n_points >= PARALLEL_MIN_POINTS

    def fill(solved):  # {index: (data, seconds)} from workers; the rest solved here
        for i, (model, params) in enumerate(spec.materials):
            mat = get_material(model, **params)
            label = repr(mat)
            if i in solved:
                d, res.seconds[label] = solved[i][:2]
            else:
                t = time.perf_counter()
                d = release_map(spec.r_c, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol)
                d = _with_units(d, spec)
                res.seconds[label] = time.perf_counter() - t
            res.labels.append(label)
            res.data[label] = d
        if not res.marks:
            res.marks = _marks(spec)
        res.wall_s = time.perf_counter() - t0
        if then is not None:
            then(res)

    if client is not None:
        from .executors import cluster_threads

        res.workers, res.executor = cluster_threads(client), "dask"
        rows = _solve_dask(spec, client, solve or _columns)
        fill(rows)
    elif parallel:  # meanwhile() while the pool starts; the marks solved here while it solves
        res.workers = workers

        def marks():
            res.marks.update(_marks(spec))

        rows = _solve_parallel(spec, workers, meanwhile, marks, fill)
    else:
        rows = {}
        fill(rows)
    for i, label in enumerate(res.labels):
        if i in rows:
            res.csv_rows[label] = rows[i][2]
    return res


def _marks(spec) -> dict:
    """The values at ``spec.mark`` per material label (none without a mark)."""
    if spec.mark is None:
        return {}
    T0 = spec.T0_N_per_m
    mats = [get_material(model, **params) for model, params in spec.materials]
    return {repr(mat): _mark(spec, mat, T0) for mat in mats}


def _mark(spec, mat, T0):
    """The values at ``spec.mark`` for one material."""
    m = release_map([spec.mark[0]], [spec.mark[1]], material=mat, r_m=spec.r_m, rtol=spec.rtol)
    m = {k: v[0, 0] for k, v in m.items()}
    if T0 is not None:
        m["edge_force_N"] = capstan.edge_force_N(
            m["T_release"], T0, m["R_rim"], spec.units["coin_radius_mm"]
        )
    return m
