"""The map's cells shared out: on a local process pool (:func:`local_chunks`,
:func:`_solve_parallel`) or a Dask cluster (:func:`dask_chunks`, :func:`_solve_dask`),
in blocks of whole ``r_c`` columns of one material, joined back into whole materials;
a map is whole or not written (:class:`MapChunkError`)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import CtrtError, WorkerDiedError
from ..model.catalog import get_material
from .map_cells import OUTCOMES, _solve_columns
from .map_csv import _csv_row_texts
from .map_spec import MapSpec, material_label

# map points per task of a local pool, at the least: a batch solve has a fixed cost
# whatever its size (0.03-0.2 s for one r_c column, 0.6-1.4 s for 150 of them), so a small
# map goes out one material a task and a 300 x 300 map in two blocks a material. (On one
# process one, two or three blocks of a 300 x 300 material cost the same, six some 0.3 s
# more; on two workers, by hand, two blocks against three: 5.9 s against 6.2 s and 6.3 s
# against 6.6 s, medians of 8 interleaved runs each, within the machine's drift.)
LOCAL_CHUNK_POINTS = 45_000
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


def _solve_parallel(spec: MapSpec, workers: int, before=None, during=None, solved=None) -> dict:
    """``{(model, params) index: (data, seconds, csv rows)}``: the tasks of
    :func:`local_chunks` solved on a pool of ``workers`` processes, which then format
    the cells. Elements are solved independently, so the result equals the serial one
    exactly.

    The pool's processes are forks of a server that imports the solvers once
    (``forkserver``, where there is one): ``before()`` runs on a thread while it does and
    the tasks are handed out (the first submissions wait for the workers), then
    ``during()`` (its error, if any, is raised first). Each block's map.csv rows are
    formatted by a second task, queued as its cells come in, so that the formatting
    fills the pool once the cells are solved: ``solved(data)`` (``{index: (data,
    seconds)}``, every cell solved) runs here meanwhile, ahead of the formatting
    (:func:`_rows_yielding`). Ctrl-C (or SIGTERM) stops the pool."""
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    from .._pool import Meanwhile, array_worker_init, close, context, materials_payload

    chunks = local_chunks(spec, workers)
    labels = [repr(get_material(model, **params)) for model, params in spec.materials]
    ctx = context()
    if ctx.get_start_method() == "forkserver":
        from multiprocessing import forkserver

        ctx.set_forkserver_preload(["__main__", __name__])  # (if it is not running yet)
        forkserver.ensure_running()  # it imports them while this process goes on
    meanwhile = Meanwhile(before)  # ... and so does before(), while the pool starts
    pool = ProcessPoolExecutor(
        min(workers, len(chunks)),
        mp_context=ctx,
        initializer=array_worker_init,
        initargs=(materials_payload(),),  # the materials registered in this process
    )
    done = False
    try:
        # in this order the pool takes them
        solving = {
            pool.submit(_solve_columns, *spec.materials[i], cols, spec): k
            for k, (i, cols) in enumerate(chunks)
        }
        meanwhile.join()
        if during is not None:
            during()
        parts, rows = {}, {}
        for fut in as_completed(solving):  # its rows are formatted after the cells left
            k = solving[fut]
            parts[k] = fut.result()
            rows[k] = pool.submit(_rows_yielding, labels[chunks[k][0]], parts[k][0])
        mine = {i: [k for k, (m, _) in enumerate(chunks) if m == i] for i in range(len(labels))}
        cols = {i: [chunks[k][1] for k in ks] for i, ks in mine.items()}
        out = {
            i: (
                _join_data(spec, i, [parts[k][0] for k in ks], cols[i]),
                sum(parts[k][1] for k in ks),
            )
            for i, ks in mine.items()
        }
        del parts
        if solved is not None:
            solved(out)
        for i, (data, seconds) in out.items():
            out[i] = (data, seconds, _join_rows([rows[k].result() for k in mine[i]], cols[i]))
        done = True
    except BrokenProcessPool:
        raise WorkerDiedError(
            "a worker process died (killed, or out of memory) while solving the map: "
            "nothing of it was written; run again, or with --workers 1"
        ) from None
    finally:  # an interrupt, a failed task or a dead worker: the other tasks stop now
        close(pool, now=not done)
    return out


NICE = 10  # how far a worker's priority drops once it formats map.csv rows


def _rows_yielding(label, d):
    """:func:`~ctrt_sim.sweep.map_csv._csv_row_texts` as a local pool's task, in a worker
    that yields the processor to the parent: once every cell is solved the parent draws
    map.png meanwhile (``solved``), and on a core of its own it is done sooner than on a
    share of one of three processes on two cores (measured on a 300 x 300 x 4 map on 2
    workers: the end, from the last cell to the files, 1.8 s against 2.7 s). A worker's
    priority is lowered once (by :data:`NICE`, where the system has ``os.nice``) and
    stays so: formatting rows is all it does after, and the pool ends with the map."""
    import multiprocessing
    import os

    global _niced
    worker = multiprocessing.parent_process() is not None  # (never the user's own process)
    if worker and not _niced and hasattr(os, "nice"):
        os.nice(NICE)
        _niced = True
    return _csv_row_texts(label, d)


_niced = False  # (per process: this worker's priority was lowered)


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
    data = _join_data(spec, i, [p[0] for p in parts], chunks)
    return data, sum(p[2] for p in parts), _join_rows([p[1] for p in parts], chunks)


def _join_data(spec, i, parts, chunks):
    """Material ``i``'s arrays from those of its column blocks ``parts`` (for the column
    index lists ``chunks``); :class:`MapChunkError` for a cell without an outcome."""
    n = len(spec.r_c)
    if not parts:
        raise _chunk_error(spec, i, range(n), "has cells without a result")
    data = _merge(parts, chunks, n)
    bad = ~np.isin(data["outcome"], OUTCOMES).all(axis=0)
    if bad.any():
        cols = np.flatnonzero(bad)
        run = cols[: 1 + int(np.argmax(np.append(np.diff(cols) != 1, True)))]
        raise _chunk_error(spec, i, run.tolist(), "has cells without a result")
    return data


def _join_rows(parts, chunks) -> str:
    """One material's map.csv rows from those of its column blocks (one text per
    ``mu_s`` row each, for the column index lists ``chunks``): row by row."""
    rows = [parts[k] for k in sorted(range(len(chunks)), key=lambda k: chunks[k][0])]
    return "".join(t for row in zip(*rows, strict=True) for t in row)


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
