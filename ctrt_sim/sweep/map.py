"""The "will the trick work?" map: over ``(r_c, mu_s)``, for each material, whether the
pocket can hold the coin at rest and, where it can, the edge tension that releases it.

Requested by a ``[map]`` table in a sweep file (its grammar: :mod:`ctrt_sim.sweep.map_spec`).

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

import numpy as np

from ..errors import CtrtError, NoEquilibriumError, SolverError, WorkerDiedError
from ..model import capstan
from ..model.batch import release_tension_batch, rim_radius_batch
from ..model.catalog import get_material
from ..model.equilibrium import release_state, rest_friction
from .map_csv import MAP_COLUMNS, _csv_row_texts, map_csv_text, write_map_csv  # noqa: F401 (re-exported)
from .map_spec import DEFAULT_MATERIALS, MapSpec, material_label  # noqa: F401 (re-exported)

PAPER_RC_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
PAPER_MU_LATEX_AL = 1.1  # ... "latex on aluminum ... as high as 1.1" (paper ref. 16)

PARALLEL_MIN_POINTS = 40_000  # below this a process pool costs more than it saves (~0.5 s)
OUTCOMES = ("holds", "cannot_hold", "beyond_limit", "not_realizable", "failed")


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
    """One task of a parallel map: ``release_map`` on the r_c columns ``cols`` (indices,
    contiguous), with the unit columns, and its map.csv lines, formatted here, in the
    worker, so that the writing is shared out too: one text per ``mu_s`` row (that
    row's lines for these columns, each ended by ``CRLF``)."""
    t = time.perf_counter()
    mat = get_material(model, **params)
    rc = [spec.r_c[j] for j in cols]
    d = _with_units(release_map(rc, spec.mu_s, material=mat, r_m=spec.r_m, rtol=spec.rtol), spec)
    return d, _csv_row_texts(repr(mat), d), time.perf_counter() - t


# map points per task of a local pool, at the least: a batch solve has a large fixed cost
# whatever its size (0.2-0.5 s for 10 points as for 10,000), so a small map goes out
# one material a task; from about this size up, splitting a material costs next to nothing
LOCAL_CHUNK_POINTS = 30_000
LOCAL_TASKS_PER_WORKER = 8  # ... and at most this many tasks per worker (a huge map)


def local_chunks(spec: MapSpec, workers: int) -> list[tuple[int, list[int]]]:
    """The map's tasks on a local pool: ``(material index, r_c column indices)``, each
    material's columns in the same number of contiguous blocks, of at least
    :data:`LOCAL_CHUNK_POINTS` points (a map of up to twice that many points a material:
    one block), at most :data:`LOCAL_TASKS_PER_WORKER` tasks per worker. Ordered block by
    block across the materials, small ``r_c`` (the costlier columns) first and the
    closed-form materials last in each round, so that the pool takes the large tasks
    first and ends on small ones.

    Parameters
    ----------
    spec : MapSpec
        The map.
    workers : int
        The pool's processes.

    Returns
    -------
    list of tuple
    """
    n, n_mu, n_mat = len(spec.r_c), max(len(spec.mu_s), 1), len(spec.materials)
    most = math.ceil(LOCAL_TASKS_PER_WORKER * max(workers, 1) / max(n_mat, 1))
    k = max(1, min(n, n * n_mu // LOCAL_CHUNK_POINTS, most))
    cuts = [j * n // k for j in range(k + 1)]
    # a closed-form material (Hookean) solves some 30 times faster: its tasks fill in last
    cheap = [
        get_material(model, **params).solver == "closed-form" for model, params in spec.materials
    ]
    order = sorted(range(n_mat), key=lambda i: cheap[i])
    return [(i, list(range(cuts[j], cuts[j + 1]))) for j in range(k) for i in order]


def _solve_parallel(spec: MapSpec, workers: int, before=None, during=None) -> dict:
    """``{(model, params) index: (data, seconds, csv rows)}``: the tasks of
    :func:`local_chunks` solved on a pool of ``workers`` processes, which also format
    the cells. Elements are solved independently, so the result equals the serial one
    exactly.

    The pool's processes are forks of a server that imports the solvers once
    (``forkserver``, where there is one): ``before()`` runs on a thread while it does and
    the tasks are handed out (the first submissions wait for the workers), then
    ``during()`` (its error, if any, is raised first), then each material's rows are
    joined as its last task comes in. Ctrl-C (or SIGTERM) stops the pool."""
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures.process import BrokenProcessPool

    from .._pool import Meanwhile, array_worker_init, close, context, materials_payload

    chunks = local_chunks(spec, workers)
    ctx = context()
    if ctx.get_start_method() == "forkserver":
        from multiprocessing import forkserver

        ctx.set_forkserver_preload(["__main__", __name__])  # (if it is not running yet)
        forkserver.ensure_running()  # it imports them while this process goes on
    meanwhile = Meanwhile(before)  # ... and so does before(), while the pool starts
    want: dict[int, list] = {i: [] for i in range(len(spec.materials))}
    futs: dict[int, list] = {i: [] for i in want}
    pool = ProcessPoolExecutor(
        min(workers, len(chunks)),
        mp_context=ctx,
        initializer=array_worker_init,
        initargs=(materials_payload(),),  # the materials registered in this process
    )
    done = False
    try:
        for i, cols in chunks:  # in this order the pool takes them
            want[i].append(cols)
            futs[i].append(pool.submit(_columns, *spec.materials[i], cols, spec))
        meanwhile.join()
        if during is not None:
            during()
        last = {i: k for k, (i, _) in enumerate(chunks)}  # each material's last task
        out = {
            i: _join(spec, i, [f.result() for f in futs[i]], want[i])
            for i in sorted(last, key=last.get)
        }
        done = True
    except BrokenProcessPool:
        raise WorkerDiedError(
            "a worker process died (killed, or out of memory) while solving the map: "
            "nothing of it was written; run again, or with --workers 1"
        ) from None
    finally:  # an interrupt, a failed task or a dead worker: the other tasks stop now
        close(pool, now=not done)
    return out


class MapChunkError(CtrtError):
    """A chunk of the map (one material's ``r_c`` columns) was not solved: it failed on
    the cluster, or its cells are missing. ``material`` (its label), ``r_c`` (first and
    last value) and ``columns`` (first and last index) name it."""

    def __init__(self, message, *, material, r_c, columns):
        super().__init__(message, key="map")
        self.material, self.r_c, self.columns = material, r_c, columns


def _chunk_error(spec, i, cols, why) -> MapChunkError:
    """The error naming the chunk of material ``i`` with the columns ``cols`` (indices)."""
    label = material_label(*spec.materials[i])
    lo, hi = min(cols), max(cols)
    rc = (spec.r_c[lo], spec.r_c[hi])
    return MapChunkError(
        f"map: the chunk {label}, r_c {rc[0]:.6g} to {rc[1]:.6g} (columns {lo}-{hi} of "
        f"{len(spec.r_c)}) {why}; no map.csv written",
        material=label,
        r_c=rc,
        columns=(lo, hi),
    )


def _join(spec, i, parts, chunks):
    """Material ``i``'s ``(data, seconds, csv rows)`` from its solved column blocks
    ``parts`` (results of :func:`_columns` for the contiguous column index lists
    ``chunks``, in any order).

    Raises :class:`MapChunkError` when a cell is left without an outcome (a chunk
    missing or short): a map is whole or not written, never a hole of NaNs."""
    n = len(spec.r_c)
    if not parts:
        raise _chunk_error(spec, i, range(n), "has cells without a result")
    data = _merge([p[0] for p in parts], chunks, n)
    bad = ~np.isin(data["outcome"], OUTCOMES).all(axis=0)
    if bad.any():
        cols = np.flatnonzero(bad)
        run = cols[: 1 + int(np.argmax(np.append(np.diff(cols) != 1, True)))]
        raise _chunk_error(spec, i, run.tolist(), "has cells without a result")
    rows = [parts[k][1] for k in sorted(range(len(chunks)), key=lambda k: chunks[k][0])]
    text = "".join(t for row in zip(*rows, strict=True) for t in row)  # row by row
    return data, sum(p[2] for p in parts), text


# map points per task on Dask (under a second of solving), kept below 16,384 so that the
# solver's arrays stay under 128 KiB: Dask's nanny starts workers with
# MALLOC_TRIM_THRESHOLD_ set, which fixes glibc's mmap threshold there, and every larger
# array is then mapped and unmapped afresh (measured: 20,000-point tasks 2-4x slower)
DASK_CHUNK_POINTS = 12_000


def dask_chunks(spec: MapSpec, threads: int) -> list[tuple[int, list[int]]]:
    """The map's tasks on Dask: ``(material index, r_c column indices)``, contiguous
    blocks of whole columns of about :data:`DASK_CHUNK_POINTS` points, and at least two
    blocks per worker thread and material while columns last.

    Parameters
    ----------
    spec : MapSpec
        The map.
    threads : int
        The cluster's worker threads.

    Returns
    -------
    list of tuple
    """
    n, n_mu = len(spec.r_c), max(len(spec.mu_s), 1)
    width = max(1, min(DASK_CHUNK_POINTS // n_mu, math.ceil(n / (2 * max(threads, 1)))))
    return [
        (i, list(range(j, min(j + width, n))))
        for i in range(len(spec.materials))
        for j in range(0, n, width)
    ]


def _solve_dask(spec: MapSpec, client, solve) -> dict:
    """As :func:`_solve_parallel`, the chunks of :func:`dask_chunks` solved by the workers
    of ``client`` (each ``solve(model, params, cols, spec)``, by default
    :func:`_columns`), with a progress bar; a material's rows are joined here as soon as
    its last chunk is in. Raises :class:`MapChunkError` for a chunk that failed for good."""
    from .. import _progress
    from .executors import cluster_threads, run_dask_calls

    chunks = dask_chunks(spec, cluster_threads(client))
    want = {i: [c for m, c in chunks if m == i] for i in range(len(spec.materials))}
    got: dict[int, dict] = {i: {} for i in want}
    out = {}
    bar = _progress.bar("map", len(spec.r_c) * len(spec.mu_s) * len(want), "points")

    def done(key, value):
        i, k = key
        got[i][k] = value
        bar.update(value[0]["r_c"].size)
        if len(got[i]) == len(want[i]):  # the material is whole: its rows, and free the parts
            out[i] = _join(spec, i, [got[i][j] for j in range(len(want[i]))], want[i])
            got[i].clear()

    calls = [
        ((i, k), solve, (*spec.materials[i], cols, spec))
        for i in want
        for k, cols in enumerate(want[i])
    ]
    try:
        failed = run_dask_calls(client, calls, done)
    finally:
        bar.close()
    if failed is not None:
        (i, k), why = failed
        raise _chunk_error(spec, i, want[i][k], f"failed on the cluster: {why}")
    for i in want:
        if i not in out:
            raise _chunk_error(spec, i, want[i][0], "never came back from the cluster")
    return out


def _merge(parts, chunks, n):
    """Arrays of the column sets ``chunks`` put back together (``n`` columns)."""
    merged = {}
    for key, first in parts[0].items():
        v = np.empty((first.shape[0], n), dtype=first.dtype)
        for d, cols in zip(parts, chunks, strict=True):
            v[:, cols] = d[key]
        merged[key] = v
    return merged


def _with_units(d, spec):
    """``d`` with the release tension in N/m and the pull on the held edge, with ``[units]``."""
    T0 = spec.T0_N_per_m
    if T0 is not None:
        d["T_release_N_per_m"] = d["T_release"] * T0
        d["edge_force_N"] = capstan.edge_force_N(
            d["T_release"], T0, d["R_rim"], spec.units["coin_radius_mm"]
        )
    return d


def compute_map(
    spec: MapSpec, workers: int | None = None, *, client=None, solve=None, meanwhile=None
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

    Returns
    -------
    MapResult
        ``seconds`` holds each material's compute time (summed over its workers),
        ``wall_s`` the time of the whole map, ``workers`` the processes (or cluster
        threads) it ran on.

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
    solved = {}
    if client is not None:
        from .executors import cluster_threads

        res.workers, res.executor = cluster_threads(client), "dask"
        solved = _solve_dask(spec, client, solve or _columns)
    elif parallel:  # meanwhile() while the pool starts; the marks solved here while it solves
        res.workers = workers
        solved = _solve_parallel(spec, workers, meanwhile, lambda: res.marks.update(_marks(spec)))
    for i, (model, params) in enumerate(spec.materials):
        mat = get_material(model, **params)
        label = repr(mat)
        if i in solved:
            d, res.seconds[label], res.csv_rows[label] = solved[i]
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
